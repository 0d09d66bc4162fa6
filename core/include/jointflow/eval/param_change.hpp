#pragma once
// How much the fitted joint parameters move from one window to the next (a stable fit on a
// rigid joint should barely move; a slip shows as one large step). DDS-free, Eigen only.
#include <cstddef>
#include <vector>

#include "jointflow/eval/metrics.hpp"
#include "jointflow/types.hpp"

namespace jointflow::eval {

// One parameter set and when it was fitted.
struct TimedParams {
  double t_s = 0.0;      // s, end of the window the parameters were fitted on
  JointParams params;    // j_t, j_s unit (normalised here anyway), o_t, o_s in m
};

// Change between two successive parameter sets.
struct ParamStep {
  double t_s = 0.0;          // s, time of the later set
  double dj_t_deg = 0.0;     // deg, angle between successive j_t
  double dj_s_deg = 0.0;     // deg, angle between successive j_s
  double do_t_m = 0.0;       // m, |o_t(k) - o_t(k-1)|
  double do_s_m = 0.0;       // m, |o_s(k) - o_s(k-1)|
};

// Angle between two axes in deg, in [0, 180]. With sign_invariant, j and -j count as the same
// axis and the result is in [0, 90]. NaN if either vector is zero.
double axis_angle_deg(const Vec3& a, const Vec3& b, bool sign_invariant = false);

// One step per consecutive pair (size = n - 1, empty for n < 2).
// sign_invariant: see axis_angle_deg (a sign flip of one axis flips the angle's sign, so by
// default it is reported as a 180 deg change).
std::vector<ParamStep> param_steps(const std::vector<TimedParams>& p, bool sign_invariant = false);

struct ParamChangeSummary {
  std::size_t steps = 0;          // number of steps
  double mean_dj_t_deg = kNaN;    // deg
  double max_dj_t_deg = kNaN;     // deg
  double mean_dj_s_deg = kNaN;    // deg
  double max_dj_s_deg = kNaN;     // deg
  double mean_do_t_m = kNaN;      // m
  double max_do_t_m = kNaN;       // m
  double mean_do_s_m = kNaN;      // m
  double max_do_s_m = kNaN;       // m
};
ParamChangeSummary summarise(const std::vector<ParamStep>& steps);

}  // namespace jointflow::eval
