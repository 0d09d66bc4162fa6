#include "jointflow/svc/shm_ports.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace jointflow::svc {

ShmPortState shm_port_state(const std::string& dir, std::uint32_t port) {
  // Fast DDS 2.9 (RobustExclusiveLock) locks this file with flock(LOCK_EX) while the port's
  // reader lives and removes it when the reader closes the port.
  const std::string path = dir + "/fastrtps_port" + std::to_string(port) + "_el";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return ShmPortState::Absent;
  const bool locked_by_other = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases our lock, if we took it
  return locked_by_other ? ShmPortState::Live : ShmPortState::LeftBehind;
}

ParticipantIdChoice choose_participant_id(std::uint32_t domain, const RtpsPortRule& rule, int limit,
                                          const std::function<ShmPortState(std::uint32_t port)>& state) {
  ParticipantIdChoice out;
  for (int id = 0; id < limit; ++id) {
    bool free = true;
    for (const std::uint32_t port : {rule.meta_port(domain, static_cast<std::uint32_t>(id)),
                                     rule.user_port(domain, static_cast<std::uint32_t>(id))}) {
      const ShmPortState s = state(port);
      if (s == ShmPortState::LeftBehind) out.left_behind.push_back(port);
      free = free && s == ShmPortState::Absent;
    }
    if (free) {
      out.id = id;
      return out;
    }
  }
  return out;
}

}  // namespace jointflow::svc
