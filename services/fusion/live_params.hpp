#pragma once
// Live: the fitter's parameters on jointflow/params, handed to each joint's core::LiveAdoption as
// they arrive, and adopted at the fusion's own boundaries as LiveAdoption decides (never waiting:
// the angles are marked Stale while the fitter is quiet). With fail-over, also says when a
// fitter's writer loses or regains its liveliness (Fast DDS has already handed its joints to the
// next strongest fitter; this reports when, and at which sample, and holds the first boundary
// after the loss for up to 35 ms for the new owner's parameters: takeover_wait.hpp).
#include <cstdint>
#include <memory>
#include <vector>

#include "joint_fusion_state.hpp"
#include "jointflow/svc/config.hpp"
#include "jointflow/svc/dds.hpp"
#include "jointflow/svc/publisher_watch.hpp"
#include "takeover_wait.hpp"

namespace jointflow::svc {

class LiveParams {
 public:
  // `failover`: live.fitter_failover (the reader is EXCLUSIVE with a liveliness lease).
  LiveParams(dds::DataReader* reader, bool failover, const LoadedConfig& cfg,
             const std::vector<std::unique_ptr<JointFusionState>>& joints, PublisherWatch* fitters);

  // Takes every JointParameters received (and, with fail-over, the liveliness changes).
  void poll();
  // At joint k's boundary that ended with its sample b (right after that output): takes what
  // arrived, adopts what LiveAdoption decides and hands the fusion its verdict on the freshness
  // of the parameters in use (AngleFusion::set_params_freshness).
  void adopt_at_boundary(std::size_t k, std::uint64_t b);

 private:
  void report_liveliness_changes();
  // Fail-over: a boundary right after joint k's owner was lost waits briefly for the next
  // owner's parameters (takeover_wait.hpp), taking what arrives meanwhile.
  void hold_for_takeover(std::size_t k, std::uint64_t b);
  void log_staleness_change(std::size_t k, std::uint64_t b, const AdoptionDecision& d);

  dds::DataReader* reader_;
  bool failover_;
  bool lost_seen_ = false;  // a fitter's writer lost its liveliness once (then regains are logged)
  const LoadedConfig& cfg_;
  const std::vector<std::unique_ptr<JointFusionState>>& joints_;
  PublisherWatch* fitters_;
  TakeoverWait takeover_;
};

}  // namespace jointflow::svc
