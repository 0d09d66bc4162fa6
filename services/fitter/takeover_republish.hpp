#pragma once
// Fail-over (live.fitter_failover): when a standby fitter writes its latest parameters again.
// DDS-free (unit-tested in tests/unit/takeover_republish_test.cpp); jointflow-fitter feeds it
// from the liveliness status of its own reader of jointflow/params and writes what due() names.
//
// Why: under exclusive ownership a reader drops every sample of the weaker fitter while the
// stronger one owns the joint. When the owner dies, a reader releases it one liveliness lease
// after its last assertion, and then takes only what the standby writes next: its next boundary
// comes up to one boundary later (250 ms at 100 Hz), and may just miss the fusion's boundary,
// costing another one. The standby watches the same liveliness with the same lease, so it notices
// the death at about the moment the readers do, and writes its newest parameters again then.
// A reader that releases the dead owner a little later than this fitter's reader still drops
// that sample, so it is written a second time `confirm_ns` later. The fusion takes a repeat of
// what it already has as nothing new (same session and boundary), so repeats cost nothing there.
// Every joint with parameters is written again, whoever owned it: the owner as this fitter's own
// reader saw it is not what the other readers see (measured on a loaded host: after a false loss
// of the primary at start, the standby's reader kept the standby as the owner while the fusion's
// had gone back to the primary, so a filter on it skipped the takeover's writes).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace jointflow::svc {

struct TakeoverRepublishParams {
  // ns after the first write of a takeover, the second (default 25 ms: half the default
  // liveliness lease, several times the spread seen between two readers' detection).
  std::int64_t confirm_ns = 25'000'000;
};

class TakeoverRepublish {
 public:
  explicit TakeoverRepublish(std::size_t joints, const TakeoverRepublishParams& p = {})
      : p_(p), joints_(joints) {}

  // This fitter published (regularly) the joint's parameters: it has something to write again.
  void published(std::size_t joint) {
    if (joint < joints_.size()) joints_[joint].has_latest = true;
  }
  // The reader's liveliness status: `lost` writers of jointflow/params other than this fitter's
  // stopped asserting since the last call. Starts a takeover: every joint is written again now
  // and after confirm_ns. A takeover during one restarts it (another fitter died).
  void writers_lost(int lost, std::int64_t now_ns) {
    if (lost <= 0) return;
    rounds_ = {now_ns, now_ns + p_.confirm_ns};
    for (auto& j : joints_) j.in_takeover = true;
    ++takeovers_;
  }
  // The joints whose latest parameters are to be written now (each round once, when due). Empty
  // when nothing is due.
  std::vector<std::size_t> due(std::int64_t now_ns) {
    std::vector<std::size_t> out;
    bool round = false;
    while (!rounds_.empty() && rounds_.front() <= now_ns) {
      rounds_.erase(rounds_.begin());
      round = true;
    }
    if (!round) return out;
    for (std::size_t k = 0; k < joints_.size(); ++k)
      if (joints_[k].in_takeover && joints_[k].has_latest) out.push_back(k);
    if (rounds_.empty())
      for (auto& j : joints_) j.in_takeover = false;
    return out;
  }
  std::uint64_t takeovers() const { return takeovers_; }

 private:
  struct Joint {
    bool has_latest = false;
    bool in_takeover = false;
  };
  TakeoverRepublishParams p_;
  std::vector<Joint> joints_;
  std::vector<std::int64_t> rounds_;  // due times of the writes still to come, ascending
  std::uint64_t takeovers_ = 0;
};

}  // namespace jointflow::svc
