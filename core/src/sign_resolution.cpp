#include "jointflow/sign_resolution.hpp"

#include <cmath>
#include <complex>

#include "jointflow/accel_angle.hpp"
#include "jointflow/position_model.hpp"

namespace jointflow {
namespace {

double circular_variance_of_difference(const AngleSeries& a) {
  std::complex<double> m(0.0, 0.0);
  for (std::size_t i = 0; i < a.acc.size(); ++i) m += std::polar(1.0, a.acc[i] - a.gyro[i]);
  if (a.acc.empty()) return 1.0;
  return 1.0 - std::abs(m) / static_cast<double>(a.acc.size());
}

}  // namespace

RelativeSignEvidence resolve_relative_sign(const SampleSpan& w, const JointParams& p) {
  RelativeSignEvidence ev;
  JointParams minus = p;
  minus.j_s = -p.j_s;
  const PlaneBasis bt = PlaneBasis::initial(p.j_t);
  ev.consistency_plus =
      circular_variance_of_difference(angle_series(w, p, bt, PlaneBasis::initial(p.j_s)));
  ev.consistency_minus =
      circular_variance_of_difference(angle_series(w, minus, bt, PlaneBasis::initial(minus.j_s)));
  double num_p = 0.0, num_m = 0.0, den = 0.0;
  for (const DerivedSample* d : w) {
    const double at = joint_centre_acceleration(d->pair.acc_t, d->pair.gyr_t, d->dgyr_t, p.o_t).dot(p.j_t);
    const double as = joint_centre_acceleration(d->pair.acc_s, d->pair.gyr_s, d->dgyr_s, p.o_s).dot(p.j_s);
    num_p += (at - as) * (at - as);
    num_m += (at + as) * (at + as);
    den += at * at + as * as;
  }
  den = std::max(den, 1e-12);
  ev.axial_plus = num_p / den;
  ev.axial_minus = num_m / den;
  constexpr double eps = 1e-6;
  const double score = std::log((ev.consistency_plus + eps) / (ev.consistency_minus + eps)) +
                       std::log((ev.axial_plus + eps) / (ev.axial_minus + eps));
  ev.sign = score <= 0.0 ? +1 : -1;
  return ev;
}

int flexion_sign_heuristic(const SampleSpan& w, const JointParams& p, double zero_mean) {
  const AngleSeries a =
      angle_series(w, p, PlaneBasis::initial(p.j_t), PlaneBasis::initial(p.j_s));
  if (a.acc.empty()) return +1;
  // The fused angle follows the accelerometer angle's low frequencies; the gyro angle is cleaner
  // within a window. Use gyro shape anchored to the accelerometer mean.
  double mean_acc = 0.0, mean_gyro = 0.0;
  for (std::size_t i = 0; i < a.acc.size(); ++i) {
    mean_acc += a.acc[i];
    mean_gyro += a.gyro[i];
  }
  const double n = static_cast<double>(a.acc.size());
  mean_acc /= n;
  mean_gyro /= n;
  if (std::isfinite(zero_mean)) {
    // Distance from the neutral pose: flexion is where the joint goes.
    const double d = std::remainder(mean_acc - zero_mean, 2.0 * M_PI);
    if (std::abs(d) > 1e-3) return d > 0.0 ? +1 : -1;
  }
  double m2 = 0.0, m3 = 0.0;
  for (double g : a.gyro) {
    const double x = g - mean_gyro;
    m2 += x * x;
    m3 += x * x * x;
  }
  return m3 >= 0.0 ? +1 : -1;
}

int canonical_axis_sign(const Vec3& j_t) {
  Eigen::Index k = 0;
  j_t.cwiseAbs().maxCoeff(&k);
  return j_t[k] >= 0.0 ? +1 : -1;
}

}  // namespace jointflow
