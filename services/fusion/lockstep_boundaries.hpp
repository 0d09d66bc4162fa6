#pragma once
// Lockstep: the fitter's update of each boundary on jointflow/boundary, taken into each joint's
// queue (JointFusionState::lockstep), and the bounded waits for one boundary's update and for the
// fitter's end of stream. Waiting at every boundary, as core::Pipeline wires fitter and fusion,
// is what makes the fusion's output equal jointflow-offline's.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "joint_fusion_state.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/publisher_watch.hpp"

namespace jointflow::svc {

class LockstepBoundaries {
 public:
  // `joints` in config order; `fitters` (may be null) is told each sample's writer.
  LockstepBoundaries(dds::DataReader* reader, const LoadedConfig& cfg,
                     const std::vector<std::unique_ptr<JointFusionState>>& joints, PublisherWatch* fitters);

  // The update of the boundary that ended with joint k's sample b, waited for up to dds
  // params_wait_ms. None when it did not come in time (counted: stalled()), when the fitter's
  // stream ended or another boundary came instead (logged), or at shutdown.
  std::optional<ParamsUpdate> wait_for(std::size_t k, std::uint64_t b);
  // Waits (up to params_wait_ms) for the fitter's end-of-stream marker of joint k: the fitter's
  // finish() updates come before it.
  void wait_end_of_stream(std::size_t k);
  // Boundaries whose parameters never came within params_wait_ms: the run went on without them
  // and exits exit_code::kStalled (README, "Exit codes").
  std::uint64_t stalled() const { return stalled_; }

 private:
  void take_received();
  // Drops joint k's updates of boundaries before b (the fusion is past them), logged.
  void drop_before(std::size_t k, std::uint64_t b);

  dds::DataReader* reader_;
  const LoadedConfig& cfg_;
  const std::vector<std::unique_ptr<JointFusionState>>& joints_;
  PublisherWatch* fitters_;
  std::uint64_t stalled_ = 0;
};

}  // namespace jointflow::svc
