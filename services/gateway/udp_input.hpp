#pragma once
// Live UDP input of the gateway: one Protobuf ImuPacket (idl/imu_packet.proto) per datagram.
// Anything that does not decode or validate is counted and dropped; nothing here can crash on
// hostile input.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "jointflow/svc/config.hpp"

namespace jointflow::gateway {

struct Reading {
  std::string sensor_id;
  std::uint64_t seq = 0;
  std::int64_t timestamp_ns = 0;  // common clock (board clock + Sensor.clock_offset_ns)
  double time_s = 0.0;
  double gyro[3] = {0, 0, 0};
  double accel[3] = {0, 0, 0};
  bool gyro_valid = true;
  bool accel_valid = true;
};

struct UdpStats {
  std::uint64_t datagrams = 0;
  std::uint64_t readings = 0;
  std::uint64_t malformed = 0;  // datagrams dropped: undecodable, unknown sensor, bad values
};

class UdpInput {
 public:
  explicit UdpInput(const svc::LoadedConfig& cfg);
  ~UdpInput();
  // Binds; returns "" or an error message.
  std::string open(const std::string& address, unsigned port);
  // Waits up to timeout_ms for datagrams and decodes what arrived. `eos` gets sensors that ended.
  void poll(int timeout_ms, std::vector<Reading>& out, std::vector<std::string>& eos);
  // Decodes one datagram (public for tests). Returns false (and counts) if it is dropped.
  bool decode(const void* data, std::size_t size, std::vector<Reading>& out, std::vector<std::string>& eos);
  const UdpStats& stats() const { return stats_; }
  unsigned port() const { return port_; }

 private:
  std::map<std::string, std::int64_t> offsets_;  // sensor id -> clock offset, ns
  int fd_ = -1;
  unsigned port_ = 0;
  UdpStats stats_;
  std::vector<char> buf_;
};

}  // namespace jointflow::gateway
