#pragma once
// Live UDP input of the gateway: one Protobuf ImuPacket (idl/imu_packet.proto) per datagram.
// Anything that does not decode or validate is counted and dropped; nothing here can crash on
// hostile input.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "jointflow/status.hpp"
#include "jointflow/svc/config.hpp"
#include "sensor_stream.hpp"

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

// A datagram can hold ~32,000 empty readings (2 bytes each); the documented batch is 5-15. More
// than this is not a board: the whole datagram is dropped (counted as oversize).
inline constexpr int kMaxReadingsPerDatagram = 256;

struct UdpStats {
  std::uint64_t datagrams = 0;
  std::uint64_t readings = 0;   // readings in the datagrams that were decoded (not dropped whole)
  std::uint64_t malformed = 0;  // datagrams dropped: undecodable, unknown sensor, non-finite values
  std::uint64_t unknown_sensor = 0;  // of the malformed: a sensor_id not in the config
  std::uint64_t oversize = 0;   // datagrams dropped: more than kMaxReadingsPerDatagram readings
  std::uint64_t eos_ignored = 0;  // end_of_stream datagrams ignored (live: see honour_end_of_stream)
  std::uint64_t accepted = 0;   // readings passed on (sum of the sensors' accepted)
};

// A sensor id from a datagram as it can be logged: printable ASCII kept, every other byte (and
// the backslash) as \xNN, at most 64 bytes of it (then "...(N bytes)"). The id is hostile input.
std::string escape_sensor_id(const std::string& raw);

class UdpInput {
 public:
  // honour_end_of_stream: forward a sensor's end_of_stream (a finite replay run with
  // --exit-at-end). Otherwise it is ignored and counted: end of stream is a replay notion, and a
  // stray one must not end fitting in a live run.
  UdpInput(const svc::LoadedConfig& cfg, bool honour_end_of_stream);
  ~UdpInput();
  // Binds: Ok, or InvalidArgument (an address that is not IPv4) / IoError (socket, bind).
  Status open(const std::string& address, unsigned port);
  // Waits up to timeout_ms for datagrams and decodes what arrived. `eos` gets sensors that ended.
  void poll(int timeout_ms, std::vector<Reading>& out, std::vector<std::string>& eos);
  // Decodes one datagram (public for tests). Returns false (and counts) if it is dropped.
  bool decode(const void* data, std::size_t size, std::vector<Reading>& out, std::vector<std::string>& eos);
  const UdpStats& stats() const { return stats_; }
  // Per-sensor reading checks and their counts (sensor id -> stream).
  const std::map<std::string, SensorStream>& streams() const { return streams_; }
  unsigned port() const { return port_; }
  // Unknown sensor ids (not in the config) seen so far, printable (escape_sensor_id), with their
  // datagram counts; at most kMaxUnknownIds names are kept, the others are summed in
  // unknown_others() (a hostile sender cannot grow this without bound).
  static constexpr std::size_t kMaxUnknownIds = 32;
  const std::map<std::string, std::uint64_t>& unknown_ids() const { return unknown_ids_; }
  std::uint64_t unknown_others() const { return unknown_others_; }
  // The names first seen since the last call (each name is returned once, for logging once).
  std::vector<std::string> take_new_unknown_ids();

 private:
  void note_unknown(const std::string& raw);
  std::map<std::string, std::int64_t> offsets_;  // sensor id -> clock offset, ns
  std::map<std::string, SensorStream> streams_;  // sensor id -> its checks
  std::map<std::string, std::uint64_t> unknown_ids_;  // printable unknown id -> datagrams
  std::uint64_t unknown_others_ = 0;                  // datagrams of ids beyond kMaxUnknownIds
  std::vector<std::string> new_unknown_;              // not yet taken by take_new_unknown_ids
  bool honour_eos_ = false;
  int fd_ = -1;
  unsigned port_ = 0;
  UdpStats stats_;
  std::vector<char> buf_;
};

}  // namespace jointflow::gateway
