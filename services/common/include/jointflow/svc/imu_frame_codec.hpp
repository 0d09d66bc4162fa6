#pragma once
// Encoding and checking of ImuFrame (idl/jointflow.idl): the gateway packs every reading of a tick
// (or of batch_ticks ticks) into one DDS sample; the consumers unpack and check it. Sensors travel
// as indices into the config's `sensor` list; SensorTable maps them back to ids and names the list
// by a hash, so a reader whose config lists other sensors rejects a frame instead of misreading it.
// No DDS here beyond the generated type: the checks are unit-tested without a participant.
#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "jointflow.h"
#include "jointflow/svc/pairing.hpp"

namespace jointflow::svc {

// The config's sensor ids in order, with their indices and the hash that identifies the list.
class SensorTable {
 public:
  explicit SensorTable(std::vector<std::string> ids);
  std::size_t size() const { return ids_.size(); }
  const std::string& id(std::size_t i) const { return ids_[i]; }
  int index(const std::string& id) const;  // -1 if not listed
  // FNV-1a (32 bit) over the ids, each followed by a 0 byte (so {"ab","c"} != {"a","bc"}).
  std::uint32_t hash() const { return hash_; }

 private:
  std::vector<std::string> ids_;
  std::unordered_map<std::string, int> index_;
  std::uint32_t hash_;
};

// One reading as the gateway has it, before packing.
struct FrameReading {
  std::uint16_t sensor = 0;  // SensorTable index
  std::uint16_t flags = 0;   // IMU_* bits
  std::uint64_t seq = 0;
  std::int64_t timestamp_ns = 0;
  double time_s = 0.0;
  std::array<double, 3> gyro{}, accel{};
};

// Packs readings into frames of at most batch_ticks ticks and IMU_FRAME_MAX_READINGS readings.
class ImuFrameBuilder {
 public:
  ImuFrameBuilder(std::uint32_t sensor_table, unsigned batch_ticks);
  // Room for `n` more readings in the pending frame (else flush first).
  bool fits(std::size_t n) const { return frame_.readings().size() + n <= msg::IMU_FRAME_MAX_READINGS; }
  void add(const FrameReading& r);  // precondition: fits(1)
  void end_tick() { ++ticks_; }
  bool ready() const { return ticks_ >= batch_ticks_ && !frame_.readings().empty(); }
  // The next end_tick() completes a batch (ready() then, if it holds a reading).
  bool next_tick_completes() const { return ticks_ + 1 >= batch_ticks_; }
  bool empty() const { return frame_.readings().empty(); }
  std::size_t pending() const { return frame_.readings().size(); }
  // The pending frame, stamped with the next frame_seq and `publish_ns`; the caller writes it,
  // then calls clear().
  msg::ImuFrame& seal(std::int64_t publish_ns);
  void clear();

 private:
  msg::ImuFrame frame_;
  unsigned batch_ticks_;
  unsigned ticks_ = 0;
  std::uint64_t next_seq_ = 0;
};

// What the consumers' checks rejected, and why.
struct FrameRejects {
  std::uint64_t frames_foreign_table = 0;  // sensor_table is not this config's sensor list
  std::uint64_t frames_oversize = 0;       // more readings than IMU_FRAME_MAX_READINGS
  std::uint64_t readings_bad_sensor = 0;   // sensor index >= number of configured sensors
  std::uint64_t readings_bad_flags = 0;    // bits other than IMU_* set
  std::uint64_t total() const {
    return frames_foreign_table + frames_oversize + readings_bad_sensor + readings_bad_flags;
  }
  std::string describe() const;  // "foreign_table=0 oversize=0 bad_sensor=2 bad_flags=0"
};

// A reading unpacked from a frame: its sensor index, flags and the pairer's reading. Values are
// not range-checked here (a NaN passes): the fitter's and the fusion's InputGuard reject those,
// counted per sensor and reason, exactly as for per-reading ImuSamples.
struct DecodedReading {
  std::uint16_t sensor = 0;
  std::uint16_t flags = 0;
  StampedReading r;
};

class ImuFrameDecoder {
 public:
  explicit ImuFrameDecoder(const SensorTable& t) : table_(t) {}
  // Appends the frame's acceptable readings to `out`, in frame order; returns how many. A frame
  // of another sensor list or over the bound is rejected whole (its indices mean nothing or it
  // was not written by a gateway); a reading with a bad index or flags is dropped alone.
  std::size_t decode(const msg::ImuFrame& f, std::vector<DecodedReading>& out);
  const FrameRejects& rejects() const { return rej_; }

 private:
  const SensorTable& table_;
  FrameRejects rej_;
};

// The ImuSample of one reading (the per-reading layout; recordings keep one message per reading).
void to_sample(const DecodedReading& d, const std::string& sensor_id, std::int64_t publish_ns, msg::ImuSample& m);

}  // namespace jointflow::svc
