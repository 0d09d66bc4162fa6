// Range checks of SimParams: a bad field is reported by name instead of producing odd data.
#include <cmath>

#include "jointflow/sim/sim_params.hpp"

namespace jointflow::sim {

namespace {
bool finite(double x) { return std::isfinite(x); }
bool finite(const Vec3& v) { return v.allFinite(); }
}  // namespace

Status validate(const SimParams& p) {
  auto bad = [](const std::string& field, const std::string& why) {
    return Status::invalid("SimParams." + field + ": " + why);
  };
  if (!finite(p.rate_hz) || p.rate_hz <= 0.0) return bad("rate_hz", "must be > 0");
  if (!finite(p.duration_s) || p.duration_s <= 0.0) return bad("duration_s", "must be > 0");
  if (p.duration_s * p.rate_hz > 1e8) return bad("duration_s", "more than 1e8 samples");
  if (!finite(p.standing_s) || p.standing_s < 0.0) return bad("standing_s", "must be >= 0");
  if (!finite(p.gait_ramp_s) || p.gait_ramp_s < 0.0) return bad("gait_ramp_s", "must be >= 0");
  for (std::size_t i = 0; i < p.pauses.size(); ++i) {
    const auto& q = p.pauses[i];
    const std::string f = "pauses[" + std::to_string(i) + "]";
    if (!finite(q.t_s) || !finite(q.duration_s) || q.duration_s < 0.0)
      return bad(f, "t_s must be finite and duration_s >= 0");
    if (q.t_s - p.gait_ramp_s < p.standing_s + p.gait_ramp_s)
      return bad(f, "must start after the initial standing phase and its fade-in");
    if (i > 0 && q.t_s - p.gait_ramp_s < p.pauses[i - 1].t_s + p.pauses[i - 1].duration_s + p.gait_ramp_s)
      return bad(f, "overlaps the previous pause (pauses must be sorted and separated by 2 ramps)");
  }
  for (std::size_t i = 0; i < p.knee_swings.size(); ++i) {
    const auto& q = p.knee_swings[i];
    const std::string f = "knee_swings[" + std::to_string(i) + "]";
    if (!finite(q.t_s) || !(q.duration_s > 0.0 && finite(q.duration_s)))
      return bad(f, "t_s must be finite and duration_s > 0");
    if (!finite(q.amplitude_deg) || !(q.freq_hz > 0.0 && finite(q.freq_hz)))
      return bad(f, "amplitude_deg must be finite and freq_hz > 0");
  }
  if (!finite(p.cadence_spm) || p.cadence_spm <= 0.0) return bad("cadence_spm", "must be > 0");
  if (!finite(p.walk_speed_mps) || p.walk_speed_mps < 0.0) return bad("walk_speed_mps", "must be >= 0");
  if (!finite(p.turn_interval_s) || p.turn_interval_s < 0.0) return bad("turn_interval_s", "must be >= 0");
  if (p.turn_interval_s > 0.0 && !(p.turn_duration_s > 0.0))
    return bad("turn_duration_s", "must be > 0");
  if (!finite(p.turn_min_deg) || !finite(p.turn_max_deg) || p.turn_min_deg > p.turn_max_deg)
    return bad("turn_min_deg", "must be <= turn_max_deg");
  for (double v : {p.pelvis_height_m, p.pelvis_bob_vert_m, p.pelvis_bob_lat_m, p.pelvis_yaw_deg,
                   p.pelvis_obliquity_deg, p.pelvis_tilt_deg, p.hip_flex_mean_deg,
                   p.hip_flex_amp_deg, p.hip_abd_amp_deg, p.hip_rot_amp_deg, p.hip_offset_m,
                   p.knee_min_deg, p.knee_loading_deg, p.knee_swing_peak_deg,
                   p.knee_standing_deg, p.azimuth_t_deg, p.azimuth_s_deg})
    if (!finite(v)) return bad("gait/mounting", "all angles and lengths must be finite");
  if (!finite(p.gait_variability) || p.gait_variability < 0.0 || p.gait_variability > 0.5)
    return bad("gait_variability", "must be in [0, 0.5]");
  if (!(p.thigh_length_m > 0.0)) return bad("thigh_length_m", "must be > 0");
  if (!(p.shank_length_m > 0.0)) return bad("shank_length_m", "must be > 0");
  if (!(p.dist_t_m >= 0.0 && p.dist_t_m <= p.thigh_length_m))
    return bad("dist_t_m", "must be in [0, thigh_length_m]");
  if (!(p.dist_s_m >= 0.0 && p.dist_s_m <= p.shank_length_m))
    return bad("dist_s_m", "must be in [0, shank_length_m]");
  if (!(p.radial_t_m >= 0.0 && p.radial_t_m < 0.5)) return bad("radial_t_m", "must be in [0, 0.5)");
  if (!(p.radial_s_m >= 0.0 && p.radial_s_m < 0.5)) return bad("radial_s_m", "must be in [0, 0.5)");
  if (!finite(p.mount_rotvec_t) || !finite(p.mount_rotvec_s)) return bad("mount_rotvec", "must be finite");
  if (!(p.wobble_deg >= 0.0 && p.wobble_deg <= 20.0)) return bad("wobble_deg", "must be in [0, 20]");
  if (!(p.wobble_min_hz > 0.0 && p.wobble_min_hz <= p.wobble_max_hz))
    return bad("wobble_min_hz", "must be > 0 and <= wobble_max_hz");
  if (!(p.wobble_trans_m_per_deg >= 0.0)) return bad("wobble_trans_m_per_deg", "must be >= 0");
  for (std::size_t i = 0; i < p.slips.size(); ++i) {
    const auto& s = p.slips[i];
    const std::string f = "slips[" + std::to_string(i) + "]";
    if (!finite(s.t_s) || !finite(s.angle_deg)) return bad(f, "t_s and angle_deg must be finite");
    if (!(s.duration_s > 0.0 && finite(s.duration_s))) return bad(f, "duration_s must be > 0");
    if (!(std::abs(s.shift_m) <= 0.2)) return bad(f, "shift_m must be in [-0.2, 0.2] m");
  }
  if (!(p.gyr_noise >= 0.0)) return bad("gyr_noise", "must be >= 0");
  if (!(p.acc_noise >= 0.0)) return bad("acc_noise", "must be >= 0");
  if (!finite(p.gyr_bias_t) || !finite(p.gyr_bias_s) || !finite(p.acc_bias_t) || !finite(p.acc_bias_s))
    return bad("bias", "must be finite");
  return Status::ok();
}

}  // namespace jointflow::sim
