// Window-to-window change of the fitted joint parameters (see param_change.hpp).
#include "jointflow/eval/param_change.hpp"

#include <algorithm>
#include <Eigen/Geometry>  // cross()
#include <cmath>

namespace jointflow::eval {

double axis_angle_deg(const Vec3& a, const Vec3& b, bool sign_invariant) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) return kNaN;
  // atan2 of |a x b| and a.b is accurate for tiny angles too, where acos of the dot loses digits.
  const double s = a.cross(b).norm() / (na * nb);
  double c = a.dot(b) / (na * nb);
  if (sign_invariant) c = std::fabs(c);
  return std::atan2(s, c) * (180.0 / 3.14159265358979323846);
}

std::vector<ParamStep> param_steps(const std::vector<TimedParams>& p, bool sign_invariant) {
  std::vector<ParamStep> out;
  for (std::size_t k = 1; k < p.size(); ++k) {
    const JointParams& a = p[k - 1].params;
    const JointParams& b = p[k].params;
    ParamStep s;
    s.t_s = p[k].t_s;
    s.dj_t_deg = axis_angle_deg(a.j_t, b.j_t, sign_invariant);
    s.dj_s_deg = axis_angle_deg(a.j_s, b.j_s, sign_invariant);
    s.do_t_m = (b.o_t - a.o_t).norm();
    s.do_s_m = (b.o_s - a.o_s).norm();
    out.push_back(s);
  }
  return out;
}

namespace {
// Mean and max of one field over the steps, ignoring NaN.
void mean_max(const std::vector<ParamStep>& steps, double ParamStep::*field, double& mean, double& mx) {
  double sum = 0.0, m = kNaN;
  std::size_t n = 0;
  for (const auto& s : steps) {
    const double v = s.*field;
    if (!std::isfinite(v)) continue;
    sum += v;
    ++n;
    m = std::isfinite(m) ? std::max(m, v) : v;
  }
  mean = n ? sum / static_cast<double>(n) : kNaN;
  mx = m;
}
}  // namespace

ParamChangeSummary summarise(const std::vector<ParamStep>& steps) {
  ParamChangeSummary s;
  s.steps = steps.size();
  mean_max(steps, &ParamStep::dj_t_deg, s.mean_dj_t_deg, s.max_dj_t_deg);
  mean_max(steps, &ParamStep::dj_s_deg, s.mean_dj_s_deg, s.max_dj_s_deg);
  mean_max(steps, &ParamStep::do_t_m, s.mean_do_t_m, s.max_do_t_m);
  mean_max(steps, &ParamStep::do_s_m, s.mean_do_s_m, s.max_do_s_m);
  return s;
}

}  // namespace jointflow::eval
