#include "jointflow/sign_resolution.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "jointflow/accel_angle.hpp"

namespace jointflow {
namespace {

// s, span of the centred mean of the (acc - gyro) phasors before their spread is taken. With the
// right relative sign acc - gyro is constant up to noise; with the wrong one it moves with the
// gait (twice the direction of the joint-centre acceleration in the plane, ~1 Hz). Soft-tissue
// wobble (3-15 Hz) makes single-sample accelerometer angles tens of degrees noisy, which raises
// both circular variances alike and hid the difference (0.02-0.04 for either sign on 1.5 s of
// exoskeleton gait with 1 deg wobble). A 0.3-s mean removes most of the wobble and keeps the gait
// band, the same span as the fusion's accelerometer smoothing (FusionParams::acc_smoothing_s).
constexpr double kPhasorSmoothingS = 0.3;

// Replaces x by its centred moving mean over span_s (by time stamp, so a strided or gapped span
// averages over the same duration); the ends average over what exists.
void centred_moving_mean(const std::vector<double>& t, double span_s, std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 3 || !(span_s > 0.0)) return;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
  std::vector<double> out(n);
  std::size_t lo = 0, hi = 0;  // [lo, hi) is the span of sample i
  for (std::size_t i = 0; i < n; ++i) {
    while (t[lo] < t[i] - 0.5 * span_s) ++lo;
    hi = std::max(hi, i + 1);
    while (hi < n && t[hi] <= t[i] + 0.5 * span_s) ++hi;
    out[i] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  x.swap(out);
}

// 1 - |mean of the unit phasors|, the phasors of acc - gyro smoothed over kPhasorSmoothingS and
// renormalised (so the smoothing lowers the noise's share instead of only shrinking the mean).
double circular_variance_of_difference(const AngleSeries& a, const std::vector<double>& t) {
  const std::size_t n = a.acc.size();
  if (n == 0) return 1.0;
  std::vector<double> re(n), im(n);
  for (std::size_t i = 0; i < n; ++i) {
    re[i] = std::cos(a.acc[i] - a.gyro[i]);
    im[i] = std::sin(a.acc[i] - a.gyro[i]);
  }
  centred_moving_mean(t, kPhasorSmoothingS, re);
  centred_moving_mean(t, kPhasorSmoothingS, im);
  std::complex<double> m(0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::complex<double> z(re[i], im[i]);
    if (std::abs(z) > 0.0) m += z / std::abs(z);
  }
  return 1.0 - std::abs(m) / static_cast<double>(n);
}

}  // namespace

RelativeSignEvidence resolve_relative_sign(const SampleSpan& w, const JointParams& p) {
  RelativeSignEvidence ev;
  JointParams minus = p;
  minus.j_s = -p.j_s;
  std::vector<double> t(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) t[i] = w[i]->pair.t;
  const PlaneBasis bt = PlaneBasis::initial(p.j_t);
  ev.consistency_plus = circular_variance_of_difference(angle_series(w, p, bt, PlaneBasis::initial(p.j_s)), t);
  ev.consistency_minus =
      circular_variance_of_difference(angle_series(w, minus, bt, PlaneBasis::initial(minus.j_s)), t);
  ev.sign = ev.consistency_plus <= ev.consistency_minus ? +1 : -1;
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
