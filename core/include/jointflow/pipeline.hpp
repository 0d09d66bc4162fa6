#pragma once
// The online pipeline of one joint, run in one process: ParameterFitter + AngleFusion wired
// exactly as the services wire them (fusion adopts each boundary's update before the next
// output). jointflow-offline is a thin CLI around this class; the lockstep services reproduce it.
#include <functional>
#include <vector>

#include "jointflow/fitter.hpp"
#include "jointflow/fusion.hpp"
#include "jointflow/input_guard.hpp"
#include "jointflow/pending_updates.hpp"
#include "jointflow/status.hpp"

namespace jointflow {

struct PipelineParams {
  FitterParams fitter;
  FusionParams fusion;
  JointZero zero;          // the joint's zero, handed to both (zero_calibration.hpp)
  InputGuardParams input;  // plausibility of the samples pushed (jointflow/input_guard.hpp)
};

// The fusion's history must hold a whole fitting window: slip re-anchoring and the zero reference
// look back over the window's samples. One rule, applied by jointflow-offline, the Python module
// and the services' config loader alike (README, "The fusion's history"):
//  - a history not given (`history` 0 and `history_s_given` false) is derived from the window: a
//    window in samples keeps max(2048, window) samples (the former fixed default), a window in
//    seconds raises history_s to at least window_s;
//  - a history given in the window's unit (history with window, history_s with window_s) that is
//    shorter than the window is refused, not raised: the message names both fields and the
//    values, so an operator who sized it learns that it was too short instead of getting another
//    history than the one asked for;
//  - a history given in the other unit (history in samples with window_s, history_s with window
//    in samples) is kept as given: the window's length in samples is known only at the data's
//    rate, so it cannot be compared before the stream starts.
// `history_s_given`: FusionParams::history_s was set by the caller (a `history` > 0 always was:
// its range starts at 64). Call after both parameter sets passed validate().
Status fit_history_to_window(PipelineParams& p, bool history_s_given);

class Pipeline {
 public:
  using AngleSink = std::function<void(const AngleOutput&)>;
  using ParamsSink = std::function<void(const ParamsUpdate&)>;

  Pipeline(const PipelineParams& p, AngleSink on_angle, ParamsSink on_params = nullptr);
  // A sample the input guard rejects is dropped (counted in guard()): it reaches neither filter.
  void push(const ImuPairSample& sample);
  // Flushes the two-sample look-ahead at the end of the stream (finish_fusion, as the fusion
  // service does).
  void finish();
  // A run-time re-zero (AngleFusion::request_zero): applies at the output of c.apply_index.
  Status request_zero(const ZeroCommand& c) { return fusion_.request_zero(c); }
  // The re-zeros' outcomes decided since the last call; at finish(), those never reached are
  // rejected (AngleFusion::cancel_pending_commands), as the fusion service does at end of stream.
  std::vector<ZeroCommandOutcome> take_command_outcomes() { return fusion_.take_command_outcomes(); }
  const AngleFusion& fusion() const { return fusion_; }
  const InputGuard& guard() const { return guard_; }

 private:
  void deliver(const ParamsUpdate& u);
  InputGuard guard_;
  ParameterFitter fitter_;
  AngleFusion fusion_;
  AngleSink on_angle_;
  ParamsSink on_params_;
};

// Convenience for tests and tools: run a whole recording.
struct PipelineRun {
  std::vector<AngleOutput> angles;
  std::vector<ParamsUpdate> updates;
  RejectCounts rejected;  // samples the input guard dropped
};
PipelineRun run_pipeline(const PipelineParams& p, const std::vector<ImuPairSample>& samples);

}  // namespace jointflow
