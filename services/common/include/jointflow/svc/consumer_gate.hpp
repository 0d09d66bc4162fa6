#pragma once
// Lockstep flow control, shared by the two lockstep publishers of IMU data (jointflow-gateway and
// jointflow-replay --lockstep): the fitter and the fusion report, per joint, how far they have
// processed the stream (jointflow/progress), and the slowest (consumer, joint) bounds what may be
// published next. ConsumerProgress is the bookkeeping (DDS-free, unit-tested in
// tests/unit/consumer_gate_test.cpp); ConsumerGate feeds it from the progress reader.
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"

namespace jointflow::svc {

class ConsumerProgress {
 public:
  // The consumers every lockstep run waits for, for each of `joints`.
  static constexpr const char* kConsumers[] = {"fitter", "fusion"};
  explicit ConsumerProgress(const std::vector<std::string>& joints);

  // One progress report. Reports of unknown consumers or joints are ignored; a report never
  // moves a consumer back (reports may arrive out of order after a reconnect).
  void report(const std::string& consumer, const std::string& joint, std::uint64_t processed_seq,
              bool finished);
  bool all_seen() const;      // every (consumer, joint) has reported at least once
  bool all_finished() const;  // every one has reported the end of its stream
  // The smallest processed_seq over all (consumer, joint); 0 before everyone reported.
  std::uint64_t min_processed() const;
  std::string missing() const;  // "fitter/knee, fusion/knee": those that never reported

 private:
  struct Consumer {
    std::uint64_t processed = 0;  // samples processed (the next expected seq)
    bool seen = false;
    bool finished = false;
  };
  std::map<std::pair<std::string, std::string>, Consumer> state_;  // (consumer, joint)
};

class ConsumerGate {
 public:
  // Waits for the fitter and the fusion of every joint of `cfg`.
  ConsumerGate(dds::DataReader* progress_reader, const LoadedConfig& cfg)
      : r_(progress_reader), progress_(joint_ids(cfg)) {}
  void poll();         // takes every progress sample waiting
  void wait(int ms);   // waits up to `ms` for a new one, then polls
  bool all_seen() const { return progress_.all_seen(); }
  bool all_finished() const { return progress_.all_finished(); }
  std::uint64_t min_processed() const { return progress_.min_processed(); }
  std::string missing() const { return progress_.missing(); }

 private:
  static std::vector<std::string> joint_ids(const LoadedConfig& cfg) {
    std::vector<std::string> ids;
    for (const auto& j : cfg.joints) ids.push_back(j.id);
    return ids;
  }
  dds::DataReader* r_;
  ConsumerProgress progress_;
};

}  // namespace jointflow::svc
