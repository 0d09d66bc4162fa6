// simulate(): samples the knee model, turns poses into IMU signals and truth, adds sensor errors.
#include "jointflow/sim/simulate.hpp"

#include <algorithm>
#include <cmath>

#include "jointflow/sim/knee_model.hpp"
#include "jointflow/sim/rng.hpp"

namespace jointflow::sim {

namespace {

constexpr double kRad2Deg = 180.0 / M_PI;
const Vec3 kGravity(0.0, 0.0, -9.81);  // m/s^2, world
constexpr std::uint64_t kNoiseStream = 100;

// Joint axis in the segment frames (common to thigh and shank): lateral for a right leg.
// With this sign d(knee)/dt = (omega_thigh - omega_shank) . j.
const Vec3 kAxisSegment(0.0, -1.0, 0.0);

std::vector<SimEvent> collect_events(const SimParams& p, const KneeModel& m) {
  std::vector<SimEvent> ev;
  if (p.standing_s > 0.0) ev.push_back({SimEvent::Kind::Standing, Sensor::T, 0.0, p.standing_s, 0.0});
  for (const auto& q : p.pauses)
    ev.push_back({SimEvent::Kind::Standing, Sensor::T, q.t_s, q.t_s + q.duration_s, 0.0});
  for (const auto& s : p.slips)
    ev.push_back({SimEvent::Kind::Slip, s.sensor, s.t_s, s.t_s + s.duration_s, s.angle_deg});
  for (const auto& q : p.knee_swings)
    ev.push_back({SimEvent::Kind::KneeSwing, Sensor::T, q.t_s, q.t_s + q.duration_s, q.amplitude_deg});
  for (const auto& tr : m.turns())
    ev.push_back({SimEvent::Kind::Turn, Sensor::T, tr.t_s, tr.t_s + tr.duration_s, tr.angle_deg});
  std::stable_sort(ev.begin(), ev.end(),
                   [](const SimEvent& a, const SimEvent& b) { return a.t_start_s < b.t_start_s; });
  return ev;
}

}  // namespace

const char* kind_name(SimEvent::Kind k) {
  switch (k) {
    case SimEvent::Kind::Standing: return "standing";
    case SimEvent::Kind::Slip: return "slip";
    case SimEvent::Kind::Turn: return "turn";
    case SimEvent::Kind::KneeSwing: return "knee_swing";
  }
  return "?";
}

Result<SimResult> simulate(const SimParams& p) {
  if (Status st = validate(p); !st) return st;
  const KneeModel model(p);
  Rng noise(p.seed, kNoiseStream);

  // Samples at t_k = k / rate for t_k < duration (a tiny tolerance absorbs rounding of k / rate).
  const auto n = static_cast<std::size_t>(std::ceil(p.duration_s * p.rate_hz - 1e-9));
  SimResult r;
  r.samples.reserve(n);
  r.clean.reserve(n);
  r.angle_deg.reserve(n);
  r.rate_dps.reserve(n);
  r.truth.reserve(n);
  r.dgyr_t.reserve(n);
  r.dgyr_s.reserve(n);
  r.mount_t = model.mount(Sensor::T);
  r.mount_s = model.mount(Sensor::S);
  r.events = collect_events(p, model);

  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / p.rate_hz;
    const KinematicState st = model.evaluate(t);
    const Mat3& rt = st.r_sensor_t.v;
    const Mat3& rs = st.r_sensor_s.v;

    ImuPairSample c;
    c.t = t;
    c.gyr_t = body_rate(st.r_sensor_t);
    c.gyr_s = body_rate(st.r_sensor_s);
    c.acc_t = rt.transpose() * (st.p_sensor_t.dd - kGravity);
    c.acc_s = rs.transpose() * (st.p_sensor_s.dd - kGravity);

    JointParams jp;
    const Vec3 axis_world = st.r_thigh.v * kAxisSegment;
    jp.j_t = rt.transpose() * axis_world;
    jp.j_s = rs.transpose() * axis_world;
    jp.o_t = rt.transpose() * (st.p_sensor_t.v - st.p_knee.v);
    jp.o_s = rs.transpose() * (st.p_sensor_s.v - st.p_knee.v);

    ImuPairSample s = c;
    // Noise drawn in a fixed order (gyr_t, acc_t, gyr_s, acc_s) even when its level is zero, so
    // the draws of a seed do not depend on which errors are enabled.
    s.gyr_t += p.gyr_bias_t + p.gyr_noise * noise.normal3();
    s.acc_t += p.acc_bias_t + p.acc_noise * noise.normal3();
    s.gyr_s += p.gyr_bias_s + p.gyr_noise * noise.normal3();
    s.acc_s += p.acc_bias_s + p.acc_noise * noise.normal3();

    r.samples.push_back(s);
    r.clean.push_back(c);
    r.angle_deg.push_back(st.knee.v * kRad2Deg);
    r.rate_dps.push_back(st.knee.d * kRad2Deg);
    r.truth.push_back(jp);
    r.dgyr_t.push_back(body_rate_dot(st.r_sensor_t));
    r.dgyr_s.push_back(body_rate_dot(st.r_sensor_s));
  }
  return r;
}

JointParams shift_to_closest_point(const JointParams& jp) {
  JointParams out = jp;
  const double l = 0.5 * (jp.o_t.dot(jp.j_t) + jp.o_s.dot(jp.j_s));
  out.o_t = jp.o_t - l * jp.j_t;
  out.o_s = jp.o_s - l * jp.j_s;
  return out;
}

}  // namespace jointflow::sim
