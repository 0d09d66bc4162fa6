#pragma once
// The consumer side of jointflow/imu for the fitter and the fusion: takes ImuSamples from the
// reader and hands each one to the pairer of every joint that uses its sensor (a shank sensor
// feeds both knee and ankle). Also reports lockstep progress on jointflow/progress.
#include <map>
#include <string>
#include <vector>

#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/pairing.hpp"
#include "jointflow/svc/sequence_gaps.hpp"

namespace jointflow::svc {

struct JointInput {
  JointSpec spec;
  JointPairer pairer;
  std::uint64_t invalid = 0;  // readings without valid gyro+accel, not used
};

class ImuInput {
 public:
  explicit ImuInput(const LoadedConfig& cfg);
  // Takes every sample the reader holds now; returns how many.
  int take(dds::DataReader* r);
  std::vector<JointInput>& joints() { return joints_; }
  // IMU samples never received (sequence gaps) of this joint's two sensors.
  std::uint64_t missing(const JointInput& j) const {
    return gaps_.missing(j.spec.proximal) + gaps_.missing(j.spec.distal);
  }

 private:
  std::vector<JointInput> joints_;
  SequenceGaps gaps_;  // per sensor id
  std::uint64_t unknown_ = 0;
};

// Lockstep flow control: tells the gateway how far this consumer has got, per joint.
class ProgressReporter {
 public:
  ProgressReporter(dds::DataWriter* w, std::string consumer, unsigned every)
      : w_(w), consumer_(std::move(consumer)), every_(every ? every : 1) {}
  // Call after each processed sample (seq = proximal seq); publishes every `every` samples.
  void processed(const std::string& joint, std::uint64_t seq);
  void publish(const std::string& joint, std::uint64_t processed_seq, bool finished);

 private:
  dds::DataWriter* w_;
  std::string consumer_;
  unsigned every_;
  std::map<std::string, std::uint64_t> count_;  // per joint
};

}  // namespace jointflow::svc
