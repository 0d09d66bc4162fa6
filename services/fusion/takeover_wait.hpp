#pragma once
// Fail-over (live.fitter_failover): how long the fusion holds a boundary for the next owner's
// parameters after its joint's owner (a fitter's parameters writer) lost its liveliness.
// DDS-free (unit-tested in tests/unit/takeover_wait_test.cpp); LiveParams feeds it the writer of
// every parameters sample it takes and each lost liveliness, and asks it at each boundary.
//
// Why: parameters change only at boundaries. When the owner dies, the fusion's reader releases it
// one lease after its last assertion; the standby notices the same loss and writes its latest
// parameters again at once and confirm_ns later (services/fitter/takeover_republish.hpp). If the
// fusion reaches a boundary in the few ms between its own detection and the standby's write
// (or the first write came just before this reader released the dead owner and was dropped), it
// would decide that boundary without them and adopt them only one boundary later (250 ms at
// 100 Hz). So a boundary that comes within hold_ns of the detection waits, at most until then,
// for a sample of another session: once per takeover, and only for the joints the lost writer
// owned here. The wait delays every joint's output (one thread) by at most hold_ns.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace jointflow::svc {

struct TakeoverWaitParams {
  // ns after the fusion saw the owner lost that a boundary may wait (default 35 ms: the standby's
  // second write comes confirm_ns = 25 ms after its own detection, plus 10 ms for the spread
  // between two readers' detection and the delivery; 0 disables the wait).
  std::int64_t hold_ns = 35'000'000;
};

// A DDS writer's identity: its GUID as an instance handle (SampleInfo::publication_handle,
// LivelinessChangedStatus::last_publication_handle).
using WriterId = std::array<std::uint8_t, 16>;

// Why a joint's last wait ended.
enum class WaitEnd { None, NewOwner, OwnerBack, TimeUp };

class TakeoverWait {
 public:
  explicit TakeoverWait(std::size_t joints, const TakeoverWaitParams& p = {}) : p_(p), joints_(joints) {}

  // A parameters sample of joint k from `writer`, fitter session `session`. One of another
  // session than the lost owner's ends the joint's wait.
  void received(std::size_t k, const WriterId& writer, std::uint64_t session) {
    if (k >= joints_.size()) return;
    Joint& j = joints_[k];
    j.writer = writer;
    j.session = session;
    if (j.deadline_ns && session != j.session_at_loss) end(j, WaitEnd::NewOwner);
  }
  // `writer` lost its liveliness (seen at now_ns): the joints whose last sample it wrote wait.
  void writer_lost(const WriterId& writer, std::int64_t now_ns) {
    for (Joint& j : joints_)
      if (j.writer && *j.writer == writer && p_.hold_ns > 0) {
        j.deadline_ns = now_ns + p_.hold_ns;
        j.session_at_loss = j.session;
      }
  }
  // `writer` asserts its liveliness again (a live fitter that missed its lease on a loaded host):
  // the joints waiting for its successor stop waiting (it still owns them).
  void writer_alive(const WriterId& writer) {
    for (Joint& j : joints_)
      if (j.deadline_ns && j.writer && *j.writer == writer) end(j, WaitEnd::OwnerBack);
  }
  // At joint k's boundary: ns still to wait for the new owner's parameters (0: decide now; the
  // wait ends for good once its time is up).
  std::int64_t wait_ns(std::size_t k, std::int64_t now_ns) {
    if (k >= joints_.size() || !joints_[k].deadline_ns) return 0;
    const std::int64_t left = *joints_[k].deadline_ns - now_ns;
    if (left <= 0) end(joints_[k], WaitEnd::TimeUp);
    return left > 0 ? left : 0;
  }
  bool waiting(std::size_t k) const { return k < joints_.size() && joints_[k].deadline_ns.has_value(); }
  // Why joint k's last wait ended (None: it never waited).
  WaitEnd last_end(std::size_t k) const { return k < joints_.size() ? joints_[k].last_end : WaitEnd::None; }

 private:
  struct Joint {
    std::optional<WriterId> writer;        // of the last parameters sample taken
    std::uint64_t session = 0;             // its fitter session
    std::uint64_t session_at_loss = 0;     // the lost owner's session
    std::optional<std::int64_t> deadline_ns;  // waiting for another session until then
    WaitEnd last_end = WaitEnd::None;
  };
  static void end(Joint& j, WaitEnd why) {
    j.deadline_ns.reset();
    j.last_end = why;
  }
  TakeoverWaitParams p_;
  std::vector<Joint> joints_;
};

}  // namespace jointflow::svc
