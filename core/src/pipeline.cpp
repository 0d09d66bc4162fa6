#include "jointflow/pipeline.hpp"

namespace jointflow {

Pipeline::Pipeline(const PipelineParams& p, AngleSink on_angle, ParamsSink on_params)
    : guard_(p.input), fitter_(p.fitter), fusion_(p.fusion), on_angle_(std::move(on_angle)),
      on_params_(std::move(on_params)) {}

void Pipeline::deliver(const ParamsUpdate& u) {
  if (on_params_) on_params_(u);
  fusion_.adopt(u);
}

// Both the fitter and the fusion delay by two samples: pushing sample k outputs sample k-2 and
// returns the update of the boundary that ended at k-2, which then applies from k-1 on.
void Pipeline::push(const ImuPairSample& sample) {
  if (!guard_.accept(sample)) return;
  if (auto out = fusion_.push(sample)) on_angle_(*out);
  if (auto u = fitter_.push(sample)) deliver(*u);
}

void Pipeline::finish() {
  PendingUpdates pending;
  for (ParamsUpdate& u : fitter_.finish()) pending.push(std::move(u));
  finish_fusion(fusion_, pending, on_angle_, [this](const ParamsUpdate& u) { deliver(u); });
}

PipelineRun run_pipeline(const PipelineParams& p, const std::vector<ImuPairSample>& samples) {
  PipelineRun run;
  run.angles.reserve(samples.size());
  Pipeline pipe(
      p, [&](const AngleOutput& a) { run.angles.push_back(a); },
      [&](const ParamsUpdate& u) { run.updates.push_back(u); });
  for (const ImuPairSample& sample : samples) pipe.push(sample);
  pipe.finish();
  run.rejected = pipe.guard().rejected();
  return run;
}

}  // namespace jointflow
