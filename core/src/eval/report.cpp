// evaluate(): every accuracy figure in one call (see report.hpp).
#include "jointflow/eval/report.hpp"

#include <cmath>

namespace jointflow::eval {

Result<EvalReport> evaluate(const Series& est_deg, const Series& ref_deg, const EvalOptions& opt) {
  EvalReport r;
  r.n_est = est_deg.size();
  AlignedPair p = align_by_time(est_deg, ref_deg, opt.align);
  if (opt.exclude_first_s > 0.0 && !est_deg.t.empty()) {
    p = drop_before(p, est_deg.t.front() + opt.exclude_first_s);
  }
  if (p.size() < 2) {
    // Say which input ran out, so a user can tell "no angle yet" from "files do not overlap".
    std::size_t finite_est = 0;
    for (double v : est_deg.v) finite_est += std::isfinite(v) ? 1 : 0;
    std::string why;
    if (finite_est == 0)
      why = "the estimate has no finite angle";
    else if (p.size() == 0 && opt.exclude_first_s > 0)
      why = "no finite estimate overlaps the reference after the first " + std::to_string(opt.exclude_first_s) + " s";
    else
      why = "fewer than 2 finite estimate samples overlap a finite reference";
    return Status::invalid("evaluate: nothing to compare: " + why + " (" + std::to_string(finite_est) + " of " +
                           std::to_string(est_deg.size()) + " estimate samples finite)");
  }
  r.n_used = p.size();
  r.t_first_s = p.t.front();
  r.t_last_s = p.t.back();
  r.fit = fit_offset_best_sign(p, opt.allow_sign_flip);
  std::vector<double> signed_ref = p.ref;
  for (double& v : signed_ref) v *= r.fit.sign;
  r.pearson_r = pearson_r(p.est, signed_ref);
  r.error_deg = errors(p, r.fit);
  r.max_error = max_abs_error(p.t, r.error_deg);
  r.abs_rmse_deg = absolute_rmse(p, r.fit.sign);
  r.moving_rms_deg = moving_rms(p.t, r.error_deg, opt.moving_window_s);
  r.recoveries = recovery_times(p.t, r.moving_rms_deg, opt.events_s, opt.recovery_threshold_deg);
  r.pair = std::move(p);
  return r;
}

}  // namespace jointflow::eval
