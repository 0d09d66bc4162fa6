#pragma once
// jointflow-fusion's service: paired IMU samples in, one angle per pair out, per joint (in
// AngleFrames, one per pass, or one JointAngle each: angle_publisher.hpp).
// Parameters change only at the boundaries of the fitter's grid:
// - live: at each boundary adopt the newest JointParameters received (never wait); the parameters
//   in use are Stale (ParamsFreshness) when the fitter has gone quiet or was restarted and has no
//   parameters yet (live_params.hpp, core LiveAdoption);
// - lockstep: at each boundary wait (bounded) for that boundary's update on jointflow/boundary,
//   exactly as core::Pipeline wires fitter and fusion, so the output equals jointflow-offline
//   (lockstep_boundaries.hpp; the end of the stream is core finish_fusion, as Pipeline's).
// The estimation is the core's (AngleFusion, InputGuard, SensorLiveness), and so is each angle's
// status (decide_angle_status, angle_status.hpp); this class converts messages and calls it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "angle_publisher.hpp"
#include "command_handler.hpp"
#include "joint_fusion_state.hpp"
#include "jointflow/input_guard.hpp"
#include "jointflow/svc/angle_csv.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/imu_input.hpp"
#include "jointflow/svc/pairing.hpp"
#include "jointflow/svc/publisher_watch.hpp"
#include "jointflowPubSubTypes.h"
#include "live_params.hpp"
#include "lockstep_boundaries.hpp"
#include "lost_sensors.hpp"

namespace jointflow::svc {

class FusionService {
 public:
  // `csv` (may be null): --angles-out; `print_every`: log one angle every N samples (0 = never).
  FusionService(const LoadedConfig& cfg, DdsNode& node, AngleCsvFiles* csv, unsigned print_every);
  bool ok() const;

  // Lockstep: tells the gateway each joint's consumer is here (progress 0).
  void announce();
  // One pass: take IMU samples, process every complete pair. Returns true when all joints ended.
  bool step();

  // End-of-run reports.
  std::uint64_t angle_write_failures() const { return angles_ ? angles_->write_failures() : 0; }
  // Lockstep boundaries whose parameters never came within dds params_wait_ms (exit code 4).
  std::uint64_t stalled_boundaries() const { return lockstep_ ? lockstep_->stalled() : 0; }
  void log_rejected() const;
  void log_commands() const { commands_->log_totals(); }

 private:
  void poll_commands();
  void prepare_one_history();
  // Pushes the pair into joint k's fusion (unless the input guard rejects it: then false).
  bool push_pair(std::size_t k, const PairedSample& p);
  void after_output(std::size_t k, const AngleOutput& out);
  void emit(std::size_t k, const AngleOutput& out);
  void write_angle(std::size_t k, const AngleOutput& o, const OutputOrigin& origin, std::int64_t input_publish_ns);
  void report_lost_sensors();
  void finish_joint(std::size_t k);

  const LoadedConfig& cfg_;
  AngleCsvFiles* csv_;
  unsigned print_every_;
  bool lockstep_mode_ = false;
  std::size_t next_prepare_ = 0;  // the joint whose history prepare_one_history() looks at first
  int live_wake_ms_ = 20;  // live: the longest wait for input (a third of live.sensor_lost_ms, 5-50 ms)
  ImuInput input_;
  bool imu_ = false;  // both IMU readers created
  dds::DataReader* boundary_ = nullptr;   // lockstep: jointflow/boundary
  dds::DataReader* params_ = nullptr;     // live: jointflow/params
  std::unique_ptr<AnglePublisher> angles_;  // dds.angle_layout: frames or one sample per angle
  dds::DataWriter* progress_w_ = nullptr;
  std::unique_ptr<ProgressReporter> progress_;
  std::unique_ptr<PublisherWatch> fitters_;   // a second fitter for one of our joints (not fail-over)
  std::unique_ptr<CommandHandler> commands_;
  std::vector<std::unique_ptr<JointFusionState>> joints_;
  std::unique_ptr<LockstepBoundaries> lockstep_;  // lockstep only
  std::unique_ptr<LiveParams> live_;              // live only
  msg::JointAngle angle_msg_;
  std::vector<InputGuard> guards_;     // per joint, the core's input guard (same limits as the fitter's)
  std::vector<LostSensorWatch> lost_;  // live only: per joint, which sensors stopped sending
};

}  // namespace jointflow::svc
