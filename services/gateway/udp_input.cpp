#include "udp_input.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "imu_packet.pb.h"

namespace jointflow::gateway {

UdpInput::UdpInput(const svc::LoadedConfig& cfg) : buf_(65536) {
  for (const auto& s : cfg.pb.sensor()) offsets_[s.id()] = s.clock_offset_ns();
}

UdpInput::~UdpInput() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpInput::open(const std::string& address, unsigned port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return std::string("socket: ") + std::strerror(errno);
  int rcvbuf = 8 << 20;  // bursts of several boards at 1 kHz
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1) return "bad UDP bind address '" + address + "'";
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0)
    return "bind " + address + ":" + std::to_string(port) + ": " + std::strerror(errno);
  socklen_t len = sizeof sa;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  port_ = ntohs(sa.sin_port);
  return "";
}

void UdpInput::poll(int timeout_ms, std::vector<Reading>& out, std::vector<std::string>& eos) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return;
  for (int i = 0; i < 256; ++i) {  // drain what is queued, bounded so the caller keeps control
    const ssize_t n = ::recv(fd_, buf_.data(), buf_.size(), MSG_DONTWAIT);
    if (n < 0) break;
    decode(buf_.data(), static_cast<std::size_t>(n), out, eos);
  }
}

bool UdpInput::decode(const void* data, std::size_t size, std::vector<Reading>& out,
                      std::vector<std::string>& eos) {
  ++stats_.datagrams;
  wire::ImuPacket pkt;
  if (size > static_cast<std::size_t>(INT32_MAX) || !pkt.ParseFromArray(data, static_cast<int>(size)) ||
      pkt.protocol_version() != 1) {
    ++stats_.malformed;
    return false;
  }
  auto off = offsets_.find(pkt.sensor_id());
  if (off == offsets_.end()) {
    ++stats_.malformed;
    return false;
  }
  const std::size_t first = out.size();
  for (const auto& r : pkt.reading()) {
    Reading x;
    x.sensor_id = pkt.sensor_id();
    x.seq = r.seq();
    // Board clock + offset may overflow int64 (undefined behaviour, found by tests/fuzz): drop.
    if (__builtin_add_overflow(r.timestamp_ns(), off->second, &x.timestamp_ns)) {
      out.resize(first);
      ++stats_.malformed;
      return false;
    }
    x.time_s = r.time_s() != 0.0 ? r.time_s() : static_cast<double>(x.timestamp_ns) * 1e-9;
    const double v[6] = {r.gx(), r.gy(), r.gz(), r.ax(), r.ay(), r.az()};
    for (double e : v) {
      if (!std::isfinite(e)) {  // one bad reading spoils the datagram: drop all of it
        out.resize(first);
        ++stats_.malformed;
        return false;
      }
    }
    std::copy(v, v + 3, x.gyro);
    std::copy(v + 3, v + 6, x.accel);
    x.gyro_valid = !r.gyro_missing();
    x.accel_valid = !r.accel_missing();
    out.push_back(x);
  }
  stats_.readings += static_cast<std::uint64_t>(pkt.reading_size());
  if (pkt.end_of_stream()) eos.push_back(pkt.sensor_id());
  return true;
}

}  // namespace jointflow::gateway
