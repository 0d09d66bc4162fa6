#pragma once
// Bounded waits, written once: "until a deadline, look whether something happened, else wait a
// little and look again". The services and clients wait this way for readers to match, for the
// lockstep consumers to appear or finish, for the fitter's boundary updates, for a command's
// answer and for a child process. DDS-free (the steps that wait on DDS are the callers'); unit-
// tested with a fake clock in tests/unit/deadline_test.cpp.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <thread>
#include <utility>

#include "jointflow/svc/process.hpp"

namespace jointflow::svc {

// The monotonic clock every wait and every paced replay uses (never the wall clock, which can
// jump). A test passes a fake clock with the same two static functions instead.
struct MonotonicClock {
  using duration = std::chrono::steady_clock::duration;
  using time_point = std::chrono::steady_clock::time_point;
  static time_point now() { return std::chrono::steady_clock::now(); }
  static void sleep_until(time_point t) { std::this_thread::sleep_until(t); }
};

// A point in time `timeout` after its construction, on `Clock` (`now()`, `duration`, `time_point`).
template <typename Clock = MonotonicClock>
class BasicDeadline {
 public:
  using duration = typename Clock::duration;
  using time_point = typename Clock::time_point;

  // A negative timeout counts as zero: the deadline has passed at once.
  explicit BasicDeadline(duration timeout) : at_(Clock::now() + std::max(timeout, duration::zero())) {}
  static BasicDeadline in_ms(std::int64_t ms) {
    return BasicDeadline(std::chrono::duration_cast<duration>(std::chrono::milliseconds(ms)));
  }

  // Reached or past: a wait of 0 ms has passed at once.
  bool passed() const { return Clock::now() >= at_; }
  // Time left, never negative.
  duration left() const { return std::max(at_ - Clock::now(), duration::zero()); }
  // Whole milliseconds left (for APIs that take an int timeout), never negative.
  int left_ms() const {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(left()).count();
    return static_cast<int>(std::min<std::int64_t>(ms, std::numeric_limits<int>::max()));
  }

 private:
  time_point at_;
};
using Deadline = BasicDeadline<>;

enum class WaitResult {
  Met,       // `met` returned true (possibly after the deadline's last step)
  TimedOut,  // the deadline passed first
  Stopped,   // `stop` returned true first (by default: a shutdown was requested)
};

// Until `deadline`: returns Met as soon as `met()` is true; otherwise Stopped when `stop()` is,
// TimedOut when the deadline has passed, and else runs `step()` (one short wait: a sleep, a DDS
// wait for data; it may also take what arrived) and looks again. `met` is always asked before the
// deadline is, so what the last step brought still counts, and a deadline already passed still
// gets one look (no step). `met` may have effects (take samples, then say whether the one waited
// for is among them).
template <typename Clock, typename Met, typename Step, typename Stop>
WaitResult wait_until(const BasicDeadline<Clock>& deadline, Met&& met, Step&& step, Stop&& stop) {
  while (true) {
    if (met()) return WaitResult::Met;
    if (stop()) return WaitResult::Stopped;
    if (deadline.passed()) return WaitResult::TimedOut;
    step();
  }
}

// As above, stopped by a shutdown request (SIGINT/SIGTERM, svc::install_shutdown_handlers).
template <typename Clock, typename Met, typename Step>
WaitResult wait_until(const BasicDeadline<Clock>& deadline, Met&& met, Step&& step) {
  return wait_until(deadline, std::forward<Met>(met), std::forward<Step>(step), [] { return shutdown_requested(); });
}

// A step that sleeps `ms` (for waits with nothing to block on).
inline auto sleep_step(int ms) {
  return [ms] { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); };
}

}  // namespace jointflow::svc
