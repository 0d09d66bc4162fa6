// The walking right leg as smooth functions of time (see sim/knee_model.hpp).
#include "jointflow/sim/knee_model.hpp"

#include <algorithm>
#include <cmath>

#include "jointflow/sim/gait_profile.hpp"
#include "jointflow/sim/rng.hpp"

namespace jointflow::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTwoPi = 2.0 * M_PI;

// Independent random streams of one seed.
enum Stream : std::uint64_t { kMount = 1, kTurns = 2, kWobbleT = 3, kWobbleS = 4, kVariability = 5 };

// 5-point Gauss-Legendre on [-1, 1]: exact for polynomials up to degree 9.
constexpr double kGlNode[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                               0.9061798459386640};
constexpr double kGlWeight[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850561891, 0.2369268850561891};

// A sum of n sinusoids with frequencies uniform in [lo, hi] Hz, random phases, and amplitudes
// sqrt(2 / n) * rms so that the RMS of the sum is about rms.
template <typename S>
S make_spectrum(Rng& rng, int n, double lo, double hi, double rms) {
  S s;
  for (int k = 0; k < n; ++k) {
    s.freq_hz.push_back(rng.uniform(lo, hi));
    s.phase.push_back(rng.uniform(0.0, kTwoPi));
    s.amp.push_back(std::sqrt(2.0 / n) * rms);
  }
  return s;
}

// Time intervals during which the gait amplitude is below 1 (standing and the fades around it).
std::vector<std::pair<double, double>> not_full_gait(const SimParams& p) {
  std::vector<std::pair<double, double>> v;
  if (p.standing_s > 0.0) v.emplace_back(-1e9, p.standing_s + p.gait_ramp_s);
  for (const auto& q : p.pauses) v.emplace_back(q.t_s - p.gait_ramp_s, q.t_s + q.duration_s + p.gait_ramp_s);
  return v;
}

}  // namespace

Jet KneeModel::Spectrum::at(double t) const {
  Jet out;
  for (std::size_t k = 0; k < amp.size(); ++k) {
    const double w = kTwoPi * freq_hz[k];
    const double x = w * t + phase[k];
    out.v += amp[k] * std::sin(x);
    out.d += amp[k] * w * std::cos(x);
    out.dd -= amp[k] * w * w * std::sin(x);
  }
  return out;
}

KneeModel::KneeModel(const SimParams& p) : p_(p) {
  stride_hz_ = p_.cadence_spm / 120.0;

  if (p_.random_mount) {
    Rng rng(p_.seed, kMount);
    mount_t_ = rng.rotation();
    mount_s_ = rng.rotation();
  } else {
    auto from_rotvec = [](const Vec3& r) -> Mat3 {
      const double a = r.norm();
      if (a < 1e-15) return Mat3::Identity();
      return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
    };
    mount_t_ = from_rotvec(p_.mount_rotvec_t);
    mount_s_ = from_rotvec(p_.mount_rotvec_s);
  }

  // Turns: only while walking at full amplitude, never overlapping a fade or a standing phase.
  if (p_.turn_interval_s > 0.0) {
    Rng rng(p_.seed, kTurns);
    const auto busy = not_full_gait(p_);
    double t = rng.uniform(0.5, 1.5) * p_.turn_interval_s;
    while (t + p_.turn_duration_s < p_.duration_s) {
      const double mag = rng.uniform(p_.turn_min_deg, p_.turn_max_deg);
      const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
      const double end = t + p_.turn_duration_s;
      const bool clash = std::any_of(busy.begin(), busy.end(), [&](const auto& b) {
        return t < b.second && end > b.first;
      });
      if (!clash) turns_.push_back({t, p_.turn_duration_s, sign * mag});
      t = end + rng.uniform(0.5, 1.5) * p_.turn_interval_s;
    }
  }

  auto make_wobble = [&](Stream stream) {
    Rng rng(p_.seed, stream);
    Wobble w;
    const double rot_rms = p_.wobble_deg * kDeg;
    const double trans_rms = p_.wobble_deg * p_.wobble_trans_m_per_deg;
    for (auto& s : w.rot) s = make_spectrum<Spectrum>(rng, 6, p_.wobble_min_hz, p_.wobble_max_hz, rot_rms);
    for (auto& s : w.trans) s = make_spectrum<Spectrum>(rng, 6, p_.wobble_min_hz, p_.wobble_max_hz, trans_rms);
    return w;
  };
  wobble_t_ = make_wobble(kWobbleT);
  wobble_s_ = make_wobble(kWobbleS);
  {
    Rng rng(p_.seed, kVariability);
    variability_ = make_spectrum<Spectrum>(rng, 4, 0.03, 0.25, p_.gait_variability);
  }

  // Cumulative walking path on a grid, so that position values match the analytic velocity
  // (only positions use it; velocities and accelerations are analytic).
  const int cells = static_cast<int>(std::ceil((p_.duration_s + 2.0) / path_step_s_)) + 1;
  path_cum_.assign(static_cast<std::size_t>(cells) + 1, Vec3::Zero());
  for (int k = 0; k < cells; ++k) {
    const double a = k * path_step_s_, half = 0.5 * path_step_s_;
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < 5; ++i) sum += kGlWeight[i] * walk_velocity(a + half + half * kGlNode[i]);
    path_cum_[static_cast<std::size_t>(k) + 1] = path_cum_[static_cast<std::size_t>(k)] + half * sum;
  }
}

Jet KneeModel::gait_amplitude(double t) const {
  Jet w = Jet::constant(1.0);
  if (p_.standing_s > 0.0) w = w * smootherstep(t, p_.standing_s, p_.gait_ramp_s);
  for (const auto& q : p_.pauses) {
    const Jet down = smootherstep(t, q.t_s - p_.gait_ramp_s, p_.gait_ramp_s);
    const Jet up = smootherstep(t, q.t_s + q.duration_s, p_.gait_ramp_s);
    w = w * (Jet::constant(1.0) - down + up);
  }
  return w;
}

Jet KneeModel::heading(double t) const {
  Jet h;
  for (const auto& tr : turns_) h = h + (tr.angle_deg * kDeg) * smootherstep(t, tr.t_s, tr.duration_s);
  return h;
}

Jet KneeModel::slip_angle(Sensor s, double t) const {
  Jet a;
  for (const auto& e : p_.slips) {
    if (e.sensor == s) a = a + (e.angle_deg * kDeg) * smootherstep(t, e.t_s, e.duration_s);
  }
  return a;
}

Jet KneeModel::slip_shift(Sensor s, double t) const {
  Jet d;
  for (const auto& e : p_.slips) {
    if (e.sensor == s) d = d + e.shift_m * smootherstep(t, e.t_s, e.duration_s);
  }
  return d;
}

Jet KneeModel::knee_swing_deg(double t) const {
  Jet k;
  for (const auto& q : p_.knee_swings) {
    if (t <= q.t_s || t >= q.t_s + q.duration_s) continue;
    const double ramp = std::min(0.5, 0.25 * q.duration_s);
    const Jet env = smootherstep(t, q.t_s, ramp) *
                    (Jet::constant(1.0) - smootherstep(t, q.t_s + q.duration_s - ramp, ramp));
    const Jet phase = Jet{kTwoPi * q.freq_hz * (t - q.t_s), kTwoPi * q.freq_hz, 0.0};
    k = k + (0.5 * q.amplitude_deg) * (env * (Jet::constant(1.0) - cos(phase)));
  }
  return k;
}

Vec3 KneeModel::walk_velocity(double t) const {
  const double v = p_.walk_speed_mps * gait_amplitude(t).v;
  const double h = heading(t).v;
  return {v * std::cos(h), v * std::sin(h), 0.0};
}

Vec3 KneeModel::path_position(double t) const {
  const int last = static_cast<int>(path_cum_.size()) - 1;
  const int k = std::clamp(static_cast<int>(std::floor(t / path_step_s_)), 0, last);
  const double a = k * path_step_s_;
  // Gauss-Legendre from the grid point to t, split so that no piece is longer than one cell.
  const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(t - a) / path_step_s_)));
  const double piece = (t - a) / pieces, half = 0.5 * piece;
  Vec3 pos = path_cum_[static_cast<std::size_t>(k)];
  for (int j = 0; j < pieces; ++j) {
    const double mid = a + (j + 0.5) * piece;
    for (int i = 0; i < 5; ++i) pos += half * kGlWeight[i] * walk_velocity(mid + half * kGlNode[i]);
  }
  return pos;
}

void KneeModel::sensor_pose(Sensor s, double t, const Jet& gait, const JetMat& r_seg,
                            const JetVec& p_origin, JetMat* r_out, JetVec* p_out) const {
  const bool is_t = s == Sensor::T;
  const Wobble& wob = is_t ? wobble_t_ : wobble_s_;
  const double azimuth = (is_t ? p_.azimuth_t_deg : p_.azimuth_s_deg) * kDeg;
  const double radial = is_t ? p_.radial_t_m : p_.radial_s_m;
  // Axial position of the cuff in the segment frame: thigh origin is the hip, shank origin the knee.
  const double axial = is_t ? -p_.thigh_length_m + p_.dist_t_m : -p_.dist_s_m;

  // The cuff frame turns about the bone line (segment z) by azimuth + slip.
  const JetMat r_cuff = rot_axis(Vec3::UnitZ(), slip_angle(s, t) + azimuth);
  // Soft tissue: small extra rotation and translation of the sensor inside the cuff.
  const JetMat r_wob = rot_axis(Vec3::UnitX(), gait * wob.rot[0].at(t)) *
                       rot_axis(Vec3::UnitY(), gait * wob.rot[1].at(t)) *
                       rot_axis(Vec3::UnitZ(), gait * wob.rot[2].at(t));
  const JetVec local = JetVec::constant(Vec3(radial, 0.0, 0.0)) +
                       gait * JetVec::from(wob.trans[0].at(t), wob.trans[1].at(t), wob.trans[2].at(t));

  *r_out = r_seg * r_cuff * r_wob * JetMat::constant(mount(s));
  const JetVec along = JetVec::from(Jet(), Jet(), Jet::constant(axial) + slip_shift(s, t));
  *p_out = p_origin + r_seg * (along + r_cuff * local);
}

KinematicState KneeModel::evaluate(double t) const {
  KinematicState st;
  st.t = t;
  st.gait = gait_amplitude(t);
  const Jet& w = st.gait;
  const Jet phase{stride_hz_ * t, stride_hz_, 0.0};  // cycles
  const Jet scale = Jet::constant(1.0) + variability_.at(t);

  // Pelvis: walking path along the heading, sway, bob and small rotations.
  const Jet psi = heading(t);
  const Jet speed = p_.walk_speed_mps * w;
  const Jet vx = speed * cos(psi), vy = speed * sin(psi);
  JetVec walk;
  walk.v = path_position(t);
  walk.d = Vec3(vx.v, vy.v, 0.0);
  walk.dd = Vec3(vx.d, vy.d, 0.0);
  const Jet lateral = p_.pelvis_bob_lat_m * (w * sin(kTwoPi * phase));
  const Jet vertical = p_.pelvis_bob_vert_m * (w * cos(2.0 * kTwoPi * phase));
  const JetVec left = JetVec::from(-sin(psi), cos(psi), Jet());
  st.p_pelvis = walk + lateral * left +
                JetVec::from(Jet(), Jet(), vertical + p_.pelvis_height_m);
  st.r_pelvis =
      rot_axis(Vec3::UnitZ(), psi + (p_.pelvis_yaw_deg * kDeg) * (w * sin(kTwoPi * phase))) *
      rot_axis(Vec3::UnitX(), (p_.pelvis_obliquity_deg * kDeg) * (w * cos(kTwoPi * phase))) *
      rot_axis(Vec3::UnitY(), (p_.pelvis_tilt_deg * kDeg) * (w * sin(2.0 * kTwoPi * phase)));

  // Hip (3 DoF). Flexion moves the knee forward: rotation by -flexion about +y. Abduction moves
  // the right thigh outward (-y): rotation by -abduction about +x.
  const Jet hip_flex = kDeg * (w * scale * hip_flexion_deg(phase, p_.hip_flex_mean_deg, p_.hip_flex_amp_deg));
  const Jet hip_abd = kDeg * (w * scale * hip_abduction_deg(phase, p_.hip_abd_amp_deg));
  const Jet hip_rot = kDeg * (w * scale * hip_rotation_deg(phase, p_.hip_rot_amp_deg));
  const JetVec p_hip = st.p_pelvis + st.r_pelvis * JetVec::constant(Vec3(0.0, -p_.hip_offset_m, 0.0));
  st.r_thigh = st.r_pelvis * rot_axis(Vec3::UnitZ(), hip_rot) * rot_axis(Vec3::UnitX(), -hip_abd) *
               rot_axis(Vec3::UnitY(), -hip_flex);

  // Knee: hinge about the thigh y axis; positive flexion moves the foot backward.
  const Jet knee_gait = knee_profile_deg(phase, p_.knee_min_deg, p_.knee_loading_deg,
                                         p_.knee_swing_peak_deg, scale);
  st.knee = kDeg * (w * knee_gait + (Jet::constant(1.0) - w) * p_.knee_standing_deg +
                    knee_swing_deg(t));
  st.p_knee = p_hip + st.r_thigh * JetVec::constant(Vec3(0.0, 0.0, -p_.thigh_length_m));
  st.r_shank = st.r_thigh * rot_axis(Vec3::UnitY(), st.knee);

  sensor_pose(Sensor::T, t, w, st.r_thigh, p_hip, &st.r_sensor_t, &st.p_sensor_t);
  sensor_pose(Sensor::S, t, w, st.r_shank, st.p_knee, &st.r_sensor_s, &st.p_sensor_s);
  return st;
}

}  // namespace jointflow::sim
