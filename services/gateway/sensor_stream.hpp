#pragma once
// Per-sensor checks of the UDP readings, after decoding (no sockets, no DDS): physical
// plausibility (jointflow/input_guard.hpp), time_s, the stream's clock and duplicates. A reading
// that fails is dropped and counted by reason; it never reaches the published stream.
//
// The stream's clock: the first accepted reading of a sensor sets it. A later reading whose
// timestamp_ns (or time_s) is more than max_clock_step_s away from the last accepted one is "off
// the clock" and dropped (one datagram at 2^62 ns used to stop the joint for the rest of the
// run: every later, correct reading looked older). Only if off-clock readings keep agreeing with
// each other for resync_s of their own time, over at least kResyncDatagrams datagrams, has the
// board's clock really moved (a reboot): the stream adopts it and says so. A reading at or
// before the last accepted timestamp, or with the last accepted seq, is a duplicate (a datagram
// sent twice, or reordered) and is dropped.
#include <cstdint>
#include <string>

#include "jointflow/input_guard.hpp"

namespace jointflow::gateway {

struct StreamCheckParams {
  InputLimits limits;              // this sensor's plausibility limits (rad/s, m/s^2)
  double max_clock_step_s = 10.0;  // s, largest jump of timestamp/time_s accepted as is
  double resync_s = 2.0;           // s of consistent off-clock readings before adopting them
};

// Why a reading was dropped (Accept = it was not).
enum class StreamVerdict { Accept, Implausible, BadTime, ClockFar, Duplicate };

struct StreamCounts {
  std::uint64_t accepted = 0;
  std::uint64_t empty = 0;        // no field set, or both gyro_missing and accel_missing
  std::uint64_t implausible = 0;  // gyro/accel beyond the limits
  std::uint64_t bad_time = 0;     // time_s not finite, or off the stream's time_s clock
  std::uint64_t clock_far = 0;    // timestamp_ns off the stream's clock
  std::uint64_t duplicate = 0;    // same seq, or timestamp not after the last accepted
  std::uint64_t resyncs = 0;      // clock changes adopted
  std::uint64_t rejected() const { return empty + implausible + bad_time + clock_far + duplicate; }
};

class SensorStream {
 public:
  static constexpr int kResyncDatagrams = 3;
  explicit SensorStream(const StreamCheckParams& p = {}) : p_(p) {}
  // datagram: a number that changes with each datagram (for the resync rule).
  StreamVerdict check(std::uint64_t seq, std::int64_t timestamp_ns, double time_s, const double* gyro,
                      bool gyro_valid, const double* accel, bool accel_valid, std::uint64_t datagram);
  StreamCounts& counts() { return counts_; }
  const StreamCounts& counts() const { return counts_; }

 private:
  bool near(std::int64_t a_ns, double a_s, std::int64_t b_ns, double b_s) const;
  StreamCheckParams p_;
  StreamCounts counts_;
  bool have_ = false;
  std::uint64_t last_seq_ = 0;
  std::int64_t last_ns_ = 0;
  double last_s_ = 0.0;
  // Off-clock readings that agree with each other: a candidate new clock.
  bool cand_ = false;
  std::int64_t cand_first_ns_ = 0, cand_last_ns_ = 0;
  double cand_last_s_ = 0.0;
  std::uint64_t cand_datagram_ = 0;
  int cand_datagrams_ = 0;
};

}  // namespace jointflow::gateway
