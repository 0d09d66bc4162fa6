#include "udp_input.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>

#include "imu_packet.pb.h"
#include "jointflow/svc/input_limits_config.hpp"

namespace jointflow::gateway {

UdpInput::UdpInput(const svc::LoadedConfig& cfg, bool honour_end_of_stream)
    : honour_eos_(honour_end_of_stream), buf_(65536) {
  for (const auto& s : cfg.pb.sensor()) {
    offsets_[s.id()] = s.clock_offset_ns();
    StreamCheckParams p;
    p.limits = svc::sensor_input_limits(cfg.pb, s.id());
    streams_.emplace(s.id(), SensorStream(p));
  }
}

UdpInput::~UdpInput() {
  if (fd_ >= 0) ::close(fd_);
}

Status UdpInput::open(const std::string& address, unsigned port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) return Status::io(std::string("socket: ") + std::strerror(errno));
  int rcvbuf = 8 << 20;  // bursts of several boards at 1 kHz
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &sa.sin_addr) != 1)
    return Status::invalid("bad UDP bind address '" + address + "'");
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0)
    return Status::io("bind " + address + ":" + std::to_string(port) + ": " + std::strerror(errno));
  socklen_t len = sizeof sa;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
  port_ = ntohs(sa.sin_port);
  return Status::ok();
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

std::string escape_sensor_id(const std::string& raw) {
  constexpr std::size_t kShown = 64;
  std::string out;
  const std::size_t n = std::min(raw.size(), kShown);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(raw[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (raw.size() > kShown) out += "...(" + std::to_string(raw.size()) + " bytes)";
  return out;
}

void UdpInput::note_unknown(const std::string& raw) {
  std::string name = escape_sensor_id(raw);
  auto it = unknown_ids_.find(name);
  if (it != unknown_ids_.end()) {
    ++it->second;
  } else if (unknown_ids_.size() < kMaxUnknownIds) {
    unknown_ids_.emplace(name, 1);
    new_unknown_.push_back(std::move(name));
  } else {
    ++unknown_others_;
  }
}

std::vector<std::string> UdpInput::take_new_unknown_ids() {
  std::vector<std::string> out;
  out.swap(new_unknown_);
  return out;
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
    ++stats_.unknown_sensor;
    note_unknown(pkt.sensor_id());
    return false;
  }
  if (pkt.reading_size() > kMaxReadingsPerDatagram) {
    ++stats_.oversize;
    return false;
  }
  for (const auto& r : pkt.reading()) {
    const double v[6] = {r.gx(), r.gy(), r.gz(), r.ax(), r.ay(), r.az()};
    for (double e : v)
      if (!std::isfinite(e)) {  // one non-finite value spoils the datagram: drop all of it
        ++stats_.malformed;
        return false;
      }
  }
  stats_.readings += static_cast<std::uint64_t>(pkt.reading_size());
  SensorStream& stream = streams_.at(pkt.sensor_id());
  for (const auto& r : pkt.reading()) {
    // Empty: nothing set at all (proto3 encodes it in 2 bytes; it used to become a zero sample),
    // or neither gyro nor accel present.
    if (r.ByteSizeLong() == 0 || (r.gyro_missing() && r.accel_missing())) {
      ++stream.counts().empty;
      continue;
    }
    Reading x;
    x.sensor_id = pkt.sensor_id();
    x.seq = r.seq();
    // Saturating: a hostile timestamp plus the offset must not overflow (undefined behaviour).
    std::int64_t ts = 0;
    if (__builtin_add_overflow(r.timestamp_ns(), off->second, &ts)) ts = r.timestamp_ns() > 0 ? INT64_MAX : INT64_MIN;
    x.timestamp_ns = ts;
    x.time_s = r.time_s() != 0.0 ? r.time_s() : static_cast<double>(x.timestamp_ns) * 1e-9;
    x.gyro[0] = r.gx(), x.gyro[1] = r.gy(), x.gyro[2] = r.gz();
    x.accel[0] = r.ax(), x.accel[1] = r.ay(), x.accel[2] = r.az();
    x.gyro_valid = !r.gyro_missing();
    x.accel_valid = !r.accel_missing();
    if (stream.check(x.seq, x.timestamp_ns, x.time_s, x.gyro, x.gyro_valid, x.accel, x.accel_valid,
                     stats_.datagrams) != StreamVerdict::Accept)
      continue;
    ++stats_.accepted;
    out.push_back(x);
  }
  if (pkt.end_of_stream()) {
    if (honour_eos_)
      eos.push_back(pkt.sensor_id());
    else
      ++stats_.eos_ignored;
  }
  return true;
}

}  // namespace jointflow::gateway
