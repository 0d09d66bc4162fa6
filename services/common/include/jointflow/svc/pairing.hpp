#pragma once
// Pairs the proximal and distal ImuSamples of one joint by timestamp (gateway common clock).
// Replays give both sensors identical timestamps; live boards are matched within a tolerance and
// a sample with no partner is dropped (counted). A sensor may feed several joints: each joint has
// its own pairer and gets its own copy of the sample.
#include <cstdint>
#include <deque>
#include <optional>

#include "jointflow/types.hpp"

namespace jointflow::svc {

struct StampedReading {
  std::uint64_t seq = 0;
  std::int64_t timestamp_ns = 0;
  double time_s = 0.0;
  Vec3 gyr = Vec3::Zero();
  Vec3 acc = Vec3::Zero();
  std::int64_t publish_ns = 0;
};

struct PairedSample {
  ImuPairSample pair;              // both sensors' readings at the proximal timestamp
  std::uint64_t seq = 0;           // proximal seq
  std::int64_t timestamp_ns = 0;   // proximal timestamp
  std::int64_t publish_ns = 0;     // later of the two gateway publish stamps
};

class JointPairer {
 public:
  explicit JointPairer(std::int64_t tolerance_ns) : tol_(tolerance_ns) {}
  void add_proximal(const StampedReading& r) { prox_.push_back(r); }
  void add_distal(const StampedReading& r) { dist_.push_back(r); }
  // Next pair if one is complete; drops readings that can no longer be paired.
  std::optional<PairedSample> next();
  void end_proximal() { prox_end_ = true; }
  void end_distal() { dist_end_ = true; }
  // Both streams ended and nothing pairable is left.
  bool finished() const { return prox_end_ && dist_end_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::int64_t tol_;
  std::deque<StampedReading> prox_, dist_;
  bool prox_end_ = false, dist_end_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace jointflow::svc
