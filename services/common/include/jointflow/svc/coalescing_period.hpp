#pragma once
// How long a live consumer that is not latency-bound (the fitter: a fit spans seconds, and the
// fusion adopts parameters at its own boundaries) waits between two passes over its input, so
// that one wake-up takes the frames of several gateway ticks instead of one each (100 wake-ups
// per second at batch_ticks 10, 1000 at 1). DDS-free; unit-tested in
// tests/unit/coalescing_period_test.cpp.
//
// The wait must not let the bounded live history (dds.live_imu_depth samples per instance, at
// least 8) overflow: a KEEP_LAST reader that is not taken from in time loses the oldest. The
// period therefore follows what each pass took: it doubles (from 1 ms, up to `max_ms`) while a
// pass took less than an eighth of the depth of one instance, and halves as soon as one took more
// than a quarter. At the default depth (256) and 1 kHz a 50-ms period takes 50 frames at
// batch_ticks 1 (a fifth of the depth) and 5 at batch_ticks 10.
#include <algorithm>
#include <cstddef>

namespace jointflow::svc {

class CoalescingPeriod {
 public:
  // depth: samples per instance the reader keeps; max_ms: the longest wait.
  CoalescingPeriod(int depth, int max_ms) : depth_(static_cast<std::size_t>(std::max(depth, 1))), max_ms_(max_ms) {}

  // After a pass that took at most `per_instance` samples of any one instance: the wait before
  // the next pass, ms (0 = none).
  int after_pass(std::size_t per_instance) {
    if (per_instance * 4 > depth_)
      period_ms_ /= 2;
    else if (per_instance * 8 < depth_)
      period_ms_ = std::min(max_ms_, period_ms_ > 0 ? 2 * period_ms_ : 1);
    return period_ms_;
  }
  int period_ms() const { return period_ms_; }

 private:
  std::size_t depth_;
  int max_ms_;
  int period_ms_ = 0;
};

}  // namespace jointflow::svc
