#pragma once
// Fast DDS 2.9 shared-memory (SHM) ports left behind by a process that was killed, and the choice
// of a participant id whose SHM ports are none of them. DDS-free (port numbers and the port lock
// files in /dev/shm), so that it is unit-tested alone. Used by DdsNode::create (dds.cpp).
//
// Why (docs/ARCHITECTURE.md, "Shared memory after a SIGKILL"): every reader participant listens
// on one SHM port, numbered by the RTPS port rule from its participant id. A process restarted
// after a SIGKILL gets the same participant id, hence the same port number; Fast DDS finds the
// dead process's port ("zombie"), unlinks it and creates a new one. A writer in another process
// that had the old port open keeps it open (Fast DDS caches it by number) and goes on pushing
// into it, unless its watchdog saw the dead listener frozen, which it only sees when the listener
// was waiting at the moment of the kill. Then the restarted reader never receives a sample from
// that writer. Choosing a participant id whose port number no dead process left behind avoids
// the reuse.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace jointflow::svc {

// The RTPS well-known unicast ports (a participant QoS's wire_protocol().port; Fast DDS'
// defaults here). All are port numbers, no unit.
struct RtpsPortRule {
  std::uint32_t base = 7400;           // portBase
  std::uint32_t domain_gain = 250;     // domainIDGain: ports per domain
  std::uint32_t participant_gain = 2;  // participantIDGain: ports per participant id
  std::uint32_t meta_unicast = 10;     // offsetd1: discovery (metatraffic) unicast
  std::uint32_t user_unicast = 11;     // offsetd3: user data unicast
  std::uint32_t meta_port(std::uint32_t domain, std::uint32_t id) const {
    return base + domain_gain * domain + meta_unicast + participant_gain * id;
  }
  std::uint32_t user_port(std::uint32_t domain, std::uint32_t id) const {
    return base + domain_gain * domain + user_unicast + participant_gain * id;
  }
};

// What the lock file of SHM port `port` (<dir>/fastrtps_port<port>_el, held by the port's reader
// while it lives) says.
enum class ShmPortState {
  Absent,      // no lock file: no reader has the port, nor had it without closing it
  Live,        // locked: a live process reads the port
  LeftBehind,  // the file is there but nobody holds the lock: its process died without closing
};
// Reads the state without creating, removing or keeping the lock file. The probe holds the lock
// for a moment; a Fast DDS process opening the same port in that moment takes the next port.
ShmPortState shm_port_state(const std::string& dir, std::uint32_t port);

struct ParticipantIdChoice {
  int id = -1;                             // -1: every id below the limit has a port in use
  std::vector<std::uint32_t> left_behind;  // SHM ports of lower ids skipped as left behind
};
// The lowest participant id in [0, limit) on `domain` whose two unicast ports (discovery, user
// data) are both Absent. A Live port is skipped as Fast DDS would skip it (the next id's ports);
// a LeftBehind one is skipped where Fast DDS would reuse it.
ParticipantIdChoice choose_participant_id(std::uint32_t domain, const RtpsPortRule& rule, int limit,
                                          const std::function<ShmPortState(std::uint32_t port)>& state);

}  // namespace jointflow::svc
