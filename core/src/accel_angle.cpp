#include "jointflow/accel_angle.hpp"

#include "jointflow/position_model.hpp"

namespace jointflow {

double accel_angle(const DerivedSample& d, const JointParams& p, const PlaneBasis& b_t,
                   const PlaneBasis& b_s) {
  const Vec3 at = joint_centre_acceleration(d.pair.acc_t, d.pair.gyr_t, d.dgyr_t, p.o_t);
  const Vec3 as = joint_centre_acceleration(d.pair.acc_s, d.pair.gyr_s, d.dgyr_s, p.o_s);
  return signed_plane_angle(b_t.project(at), b_s.project(as));
}

AngleSeries angle_series(const SampleSpan& w, const JointParams& p, const PlaneBasis& b_t,
                         const PlaneBasis& b_s) {
  AngleSeries a;
  a.gyro.reserve(w.size());
  a.acc.reserve(w.size());
  double g = 0.0, prev_rate = 0.0, prev_t = 0.0, prev_acc = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const DerivedSample& d = *w[i];
    const double rate = relative_rate(d.pair, p);
    if (i > 0) g += trapezoid_step(rate, prev_rate, d.pair.t - prev_t);
    const double raw = accel_angle(d, p, b_t, b_s);
    const double acc = i == 0 ? raw : unwrap_near(raw, prev_acc);
    a.gyro.push_back(g);
    a.acc.push_back(acc);
    prev_rate = rate;
    prev_t = d.pair.t;
    prev_acc = acc;
  }
  return a;
}

}  // namespace jointflow
