#include "jointflow/pipeline.hpp"

#include <algorithm>
#include <string>

namespace jointflow {

namespace {
constexpr int kMinDerivedHistory = 2048;  // samples, the former fixed default

std::string number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);  // "30.000000" -> "30."
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
}  // namespace

Status fit_history_to_window(PipelineParams& p, bool history_s_given) {
  const FitterParams& fi = p.fitter;
  FusionParams& fu = p.fusion;
  const bool history_given = fu.history > 0;
  const bool window_in_samples = fi.window > 0;
  if (!history_given && !history_s_given) {
    if (window_in_samples)
      fu.history = std::max(kMinDerivedHistory, fi.window);
    else
      fu.history_s = std::max(fu.history_s, fi.window_s);
    return Status::ok();
  }
  const char* why = " (the fusion's history must hold a whole fitting window: slip re-anchoring and the zero "
                    "reference look back over it)";
  if (history_given && window_in_samples && fu.history < fi.window)
    return Status::invalid("history must be >= fitter.window: " + std::to_string(fu.history) + " < " +
                           std::to_string(fi.window) + " samples" + why);
  if (!history_given && history_s_given && !window_in_samples && fu.history_s < fi.window_s)
    return Status::invalid("history_s must be >= fitter.window_s: " + number(fu.history_s) + " < " +
                           number(fi.window_s) + " s" + why);
  return Status::ok();
}

Pipeline::Pipeline(const PipelineParams& p, AngleSink on_angle, ParamsSink on_params)
    : guard_(p.input), fitter_(p.fitter, p.zero), fusion_(p.fusion, p.zero), on_angle_(std::move(on_angle)),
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
