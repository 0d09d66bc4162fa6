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

class SequenceGaps {
 public:
  enum class Kind { First, InOrder, Gap, Repeat };
  struct Observation {
    Kind kind;
    std::uint64_t expected = 0;  // the number the key was waiting for (unset for First)
    std::uint64_t got = 0;
    std::uint64_t missing = 0;   // got - expected for a Gap, else 0
  };

  Observation observe(const std::string& key, std::uint64_t seq) {
    auto [it, inserted] = keys_.try_emplace(key);
    State& s = it->second;
    Observation o{Kind::First, s.next, seq, 0};
    if (!inserted) {
      if (seq == s.next) {
        o.kind = Kind::InOrder;
      } else if (seq > s.next) {
        o.kind = Kind::Gap;
        o.missing = seq - s.next;
        s.missing += o.missing;
        total_ += o.missing;
      } else {
        o.kind = Kind::Repeat;
      }
    }
    s.next = seq + 1;
    return o;
  }

  // Samples missing so far for `key` (0 for a key never seen), and over every key.
  std::uint64_t missing(const std::string& key) const {
    auto it = keys_.find(key);
    return it == keys_.end() ? 0 : it->second.missing;
  }
  std::uint64_t total_missing() const { return total_; }

 private:
  struct State {
    std::uint64_t next = 0;
    std::uint64_t missing = 0;
  };
  std::map<std::string, State> keys_;
  std::uint64_t total_ = 0;
};

}  // namespace jointflow::svc
