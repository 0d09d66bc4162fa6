#pragma once
// One joint's state in jointflow-fusion: its AngleFusion, where each of its outputs came from
// (the pair's seq and stamps, for the JointAngle), the fitter's boundary grid, and what each mode
// keeps about the fitter's parameters (lockstep: the boundaries' updates received; live: the core's
// LiveAdoption). DDS-free: the service converts messages and calls these.
#include <cstdint>
#include <deque>
#include <optional>

#include "jointflow/boundary_grid.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/live_adoption.hpp"
#include "jointflow/pending_updates.hpp"
#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

// The pair an output was made from (its JointAngle's seq, timestamp_ns, source_publish_ns).
struct OutputOrigin {
  std::uint64_t seq = 0;
  std::int64_t timestamp_ns = 0;
  std::int64_t publish_ns = 0;
};

// The origins of the pairs pushed and not yet output, in order. The fusion outputs every pushed
// pair once, in order, two pushes later (or at the end of the stream).
class OutputOrigins {
 public:
  void push(const OutputOrigin& o) { q_.push_back(o); }
  // The origin of output `index`, forgetting it and every older one; all zero when unknown.
  OutputOrigin take(std::uint64_t index);

 private:
  std::deque<OutputOrigin> q_;
  std::uint64_t base_ = 0;  // output index of q_.front()
};

// Live: what the fusion keeps about the fitter's parameters besides the core's decision.
struct LiveParamsState {
  explicit LiveParamsState(const LiveAdoptionParams& p) : adoption(p) {}
  LiveAdoption adoption;              // which parameters to adopt, and their freshness (core)
  std::uint64_t pushed = 0;           // pairs pushed: the local index of the next one
  std::optional<std::uint64_t> last_received_session;  // (logged when it changes)
  ParamsFreshness freshness = ParamsFreshness::Current;  // as last set (logged on change)
  bool ever_fresh = false;            // has been tracking with parameters since start
};

// Lockstep: the updates of the fitter's boundaries on jointflow/boundary, received, not yet adopted.
struct LockstepParamsState {
  PendingUpdates boundaries;
  bool end_of_stream = false;         // the fitter's end-of-stream marker came
  std::uint64_t fitter_first_seq = 0; // the seq the fitter's stream started at (newest update)
};

// One joint's fusion state in jointflow-fusion: its AngleFusion and what the service keeps beside it.
struct JointFusionState {
  JointFusionState(const JointConfig& spec, const LoadedConfig& cfg);

  // Whether the boundary of the fitter's grid ends with output `index`. False while the grid is
  // not known (it needs the stream's rate: no boundary falls before it is).
  bool is_boundary(std::uint64_t index);

  AngleFusion fusion;
  OutputOrigins origins;
  bool started = false;
  std::uint64_t first_seq = 0;        // seq of the stream's first pair
  std::uint64_t last_seq = 0;         // seq of the newest pair
  bool finished = false;
  std::uint64_t outputs = 0;          // angles published (numbered from 0 without gaps)
  std::int64_t input_publish_ns = 0;  // gateway publish of the newest pushed pair (it releases the output)
  LockstepParamsState lockstep;
  LiveParamsState live;

 private:
  const FusionParams fusion_params_;
  const FitterParams fitter_params_;
  // The fitter's own grid, derived as the fitter derives it: from the rate of the stream's first
  // time stamps (sample_rate.hpp), measured by this joint's fusion; none until then.
  std::optional<BoundaryGrid> grid_;
};

}  // namespace jointflow::svc
