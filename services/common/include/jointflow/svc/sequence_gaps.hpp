#pragma once
// Per-key sequence accounting: each publisher numbers its samples 0, 1, 2, ... per key (sensor,
// joint), so a consumer can tell how many it never received. Used by the fitter and the fusion
// (IMU samples per sensor; with dds.imu_best_effort a loss is possible and must be reported, not
// hidden) and by jointflow-record. Header-only and DDS-free so that it is unit-tested alone.
//
// The first sample of a key sets the baseline: a consumer that joins a live stream late has not
// lost what was published before it started. A number below the expected one (a repeat, or a
// publisher that restarted from 0) is reported as such and re-baselines the key.
#include <cstdint>
#include <map>
#include <string>

namespace jointflow::svc {

// One key's sequence accounting (see the file comment); SequenceGaps keeps one per key name,
// ImuInput one per sensor index (no string lookup per reading).
class SequenceCounter {
 public:
  enum class Kind { First, InOrder, Gap, Repeat };
  struct Observation {
    Kind kind;
    std::uint64_t expected = 0;  // the number the key was waiting for (unset for First)
    std::uint64_t got = 0;
    std::uint64_t missing = 0;   // got - expected for a Gap, else 0
  };

  Observation observe(std::uint64_t seq) {
    Observation o{Kind::First, next_, seq, 0};
    if (seen_) {
      if (seq == next_) {
        o.kind = Kind::InOrder;
      } else if (seq > next_) {
        o.kind = Kind::Gap;
        o.missing = seq - next_;
        missing_ += o.missing;
      } else {
        o.kind = Kind::Repeat;
      }
    }
    seen_ = true;
    next_ = seq + 1;
    return o;
  }
  std::uint64_t missing() const { return missing_; }

 private:
  bool seen_ = false;
  std::uint64_t next_ = 0;
  std::uint64_t missing_ = 0;
};

class SequenceGaps {
 public:
  using Kind = SequenceCounter::Kind;
  using Observation = SequenceCounter::Observation;

  Observation observe(const std::string& key, std::uint64_t seq) {
    const Observation o = keys_[key].observe(seq);
    total_ += o.missing;
    return o;
  }

  // Samples missing so far for `key` (0 for a key never seen), and over every key.
  std::uint64_t missing(const std::string& key) const {
    auto it = keys_.find(key);
    return it == keys_.end() ? 0 : it->second.missing();
  }
  std::uint64_t total_missing() const { return total_; }

 private:
  std::map<std::string, SequenceCounter> keys_;
  std::uint64_t total_ = 0;
};

}  // namespace jointflow::svc
