#pragma once
// The pacing of a replay in real time or at x rate, written once for the three programs that
// replay a recorded stream on a clock: jointflow-gateway (CSV or simulator source),
// jointflow-replay (MCAP recordings) and jointflow-imu-emulator (UDP packets). DDS-free; unit-
// tested with a fake clock in tests/unit/replay_pacer_test.cpp.
//
// The schedule is fixed at start(): the sample `offset_s` source seconds after the first one is
// due `offset_s / rate` seconds after it. Each sample is measured against that schedule, not
// against the previous sample, so a replay that fell behind (a stall, a slow reader, a loaded
// machine) catches up by not sleeping until it is on time again, instead of shifting every later
// sample by the stall.
#include <chrono>

#include "jointflow/svc/deadline.hpp"
#include "jointflow/svc/process.hpp"

namespace jointflow::svc {

template <typename Clock = MonotonicClock>
class BasicReplayPacer {
 public:
  using duration = typename Clock::duration;
  using time_point = typename Clock::time_point;
  // The longest single sleep: a stop request (SIGTERM) is seen within it even across a long gap
  // of the source at a slow rate.
  static constexpr std::chrono::milliseconds kSlice{100};

  // `rate`: speed factor, 1 = real time, 2 = twice as fast; 0 or less = as fast as possible (never
  // waits). The schedule starts now (see start()).
  explicit BasicReplayPacer(double rate) : rate_(rate), start_(Clock::now()) {}

  // Starts the schedule now: the sample at offset 0 is due at once. For each pass of a loop.
  void start() { start_ = Clock::now(); }
  bool paced() const { return rate_ > 0; }
  // When the sample `offset_s` source seconds after the first is due.
  time_point due(double offset_s) const {
    return start_ + std::chrono::duration_cast<duration>(std::chrono::duration<double>(offset_s / rate_));
  }

  // Waits until the sample at `offset_s` is due. Sleeps only while ahead of the schedule (never a
  // negative time: a late sample returns at once), in slices of at most kSlice, asking `stop()`
  // before each. False when `stop()` ended the wait, true otherwise (also when not paced).
  template <typename Stop>
  bool wait_for(double offset_s, Stop&& stop) {
    if (!paced()) return true;
    const time_point at = due(offset_s);
    while (true) {
      if (stop()) return false;
      const time_point now = Clock::now();
      if (now >= at) return true;
      Clock::sleep_until(std::min(at, now + std::chrono::duration_cast<duration>(kSlice)));
    }
  }
  // As above, stopped by a shutdown request (SIGINT/SIGTERM).
  bool wait_for(double offset_s) {
    return wait_for(offset_s, [] { return shutdown_requested(); });
  }

 private:
  double rate_;
  time_point start_;
};
using ReplayPacer = BasicReplayPacer<>;

}  // namespace jointflow::svc
