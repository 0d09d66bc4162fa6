#include "jointflow/fusion.hpp"

#include <cmath>
#include <complex>

#include "jointflow/accel_angle.hpp"
#include "jointflow/position_model.hpp"

namespace jointflow {

namespace {
constexpr double kGravity = 9.81;  // m/s^2
}  // namespace

const char* to_string(AngleStatus s) {
  switch (s) {
    case AngleStatus::Initialising: return "initialising";
    case AngleStatus::Tracking: return "tracking";
    case AngleStatus::Held: return "held";
    case AngleStatus::SlipRecovery: return "slip_recovery";
    case AngleStatus::Stale: return "stale";
  }
  return "unknown";
}

AngleFusion::AngleFusion(const FusionParams& params)
    : p_(params),
      s_(static_cast<std::size_t>(std::max(params.history, 64)), params.ckf_q, params.ckf_r, params.ckf_p0) {}

std::optional<AngleOutput> AngleFusion::push(const ImuPairSample& s) {
  const std::optional<DerivedSample> d = s_.delay.push(s);
  if (!d) return std::nullopt;
  return process(*d);
}

std::vector<AngleOutput> AngleFusion::finish() {
  std::vector<AngleOutput> out;
  for (const DerivedSample& d : s_.delay.finish()) out.push_back(process(d));
  return out;
}

std::optional<AngleOutput> AngleFusion::finish_next() {
  if (s_.pending_tail.empty() && !s_.tail_taken) {
    s_.pending_tail = s_.delay.finish();
    s_.tail_taken = true;
  }
  if (s_.tail_pos >= s_.pending_tail.size()) return std::nullopt;
  return process(s_.pending_tail[s_.tail_pos++]);
}

double AngleFusion::accel_angle(const DerivedSample& d) const {
  return jointflow::accel_angle(d, s_.current, s_.basis_t, s_.basis_s);
}

double AngleFusion::accel_angle_with_magnitude(const DerivedSample& d, double* in_plane) const {
  const Vec3 at = joint_centre_acceleration(d.s.acc_t, d.s.gyr_t, d.dgyr_t, s_.current.o_t);
  const Vec3 as = joint_centre_acceleration(d.s.acc_s, d.s.gyr_s, d.dgyr_s, s_.current.o_s);
  const Eigen::Vector2d ut = s_.basis_t.project(at), us = s_.basis_s.project(as);
  *in_plane = std::min(ut.norm(), us.norm());
  return signed_plane_angle(ut, us);
}

AngleOutput AngleFusion::process(const DerivedSample& d) {
  s_.history.append(d);
  AngleOutput o;
  o.index = d.index;
  o.t = d.s.t;
  s_.last_index = d.index;
  s_.any_output = true;
  if (!s_.has_params) {
    s_.out_angle[d.index % s_.out_angle.size()] = std::numeric_limits<double>::quiet_NaN();
    return o;
  }
  const double rate = relative_rate(d.s, s_.current);
  double in_plane = 0.0;  // m/s^2, the smaller in-plane joint-centre acceleration
  const double raw = accel_angle_with_magnitude(d, &in_plane);
  if (s_.have_prev) {
    s_.gyro_angle += 0.5 * (rate + s_.prev_rate) * (d.s.t - s_.prev_t);  // trapezoid (trap 6)
    // Unwrap next to the current estimate, not next to the previous accelerometer angle: when the
    // in-plane acceleration passes near zero the raw angle spins, and following it would leave
    // the accelerometer angle a full turn off.
    s_.acc_angle = unwrap_near(raw + s_.acc_offset, s_.gyro_angle + s_.ckf.estimate());
  } else {
    s_.gyro_angle = 0.0;
    s_.acc_angle = raw + s_.acc_offset;
    s_.have_prev = true;
    // The paper starts the filter at x0 = 0, i.e. the output at the arbitrary gyro-angle zero,
    // and lets it converge (a 10 deg transient on the RING recording). Start at the first
    // accelerometer angle instead; P0 still lets the next measurements correct it.
    s_.ckf.set_estimate(s_.acc_angle - s_.gyro_angle);
  }
  s_.prev_rate = rate;
  s_.prev_t = d.s.t;
  // The angle of a vector of length m measured with noise s has noise s/m: trust the
  // accelerometer angle less when the in-plane acceleration is small (a near-vertical axis,
  // free fall). R is the paper's at 1 g.
  const double scale = kGravity / std::max(in_plane, p_.min_in_plane_acc);
  double r = p_.ckf_r * scale * scale;
  // Adaptive R: the observed spread of the innovation (soft-tissue accelerations can make the
  // accelerometer angle far noisier than the paper's R assumes). Exponential average.
  const double innov = s_.acc_angle - s_.gyro_angle - s_.ckf.estimate();
  if (p_.adaptive_r_tau_s > 0.0 && s_.have_innov) {
    const double a = std::min(1.0, (d.s.t - s_.last_innov_t) / p_.adaptive_r_tau_s);
    s_.innov_var += a * (innov * innov - s_.innov_var);
  } else if (!s_.have_innov) {
    s_.innov_var = 0.0;
    s_.have_innov = true;
  }
  s_.last_innov_t = d.s.t;
  if (p_.adaptive_r_tau_s > 0.0) r = std::max(r, s_.innov_var);
  const double dx = s_.ckf.update(s_.acc_angle - s_.gyro_angle, r);
  const double fused = s_.gyro_angle + dx;
  s_.out_angle[d.index % s_.out_angle.size()] = fused;
  try_settle_zero(d.s.t);
  o.angle = fused + s_.zero_offset;
  o.angle_gyro = s_.gyro_angle + s_.zero_offset;
  o.angle_acc = s_.acc_angle + s_.zero_offset;
  o.params_version = s_.version;
  o.zero_settled = s_.zero_settled;
  switch (s_.fit_status) {
    case FitStatus::Held: o.status = AngleStatus::Held; break;
    case FitStatus::SlipRefit: o.status = AngleStatus::SlipRecovery; break;
    default: o.status = AngleStatus::Tracking; break;
  }
  if (s_.stale) o.status = AngleStatus::Stale;
  return o;
}

void AngleFusion::adopt(const ParamsUpdate& u) {
  if (!u.has_params) return;
  s_.fit_status = u.status;
  if (s_.has_params && u.version == s_.version) return;  // same parameters (held window, check)
  if (!s_.has_params) {
    s_.basis_t = PlaneBasis::initial(u.params.j_t);
    s_.basis_s = PlaneBasis::initial(u.params.j_s);
  } else {
    // Carry the plane basis over so the accelerometer angle keeps its zero (trap 5), then remove
    // what is left of the jump: the mean difference between the old and the new accelerometer
    // angle over the fitted samples still in the history.
    const JointParams old = s_.current;
    const PlaneBasis old_t = s_.basis_t, old_s = s_.basis_s;
    s_.basis_t = s_.basis_t.carried_to(u.params.j_t);
    s_.basis_s = s_.basis_s.carried_to(u.params.j_s);
    if (!(u.status == FitStatus::SlipRefit && u.slip_sample >= 0) && s_.any_output) {
      std::complex<double> m(0.0, 0.0);
      const std::uint64_t first = std::max<std::uint64_t>(u.fit_first_sample, s_.history.first_available());
      for (std::uint64_t k = first; k <= std::min<std::uint64_t>(u.fit_last_sample, s_.last_index); ++k) {
        const DerivedSample& d = s_.history.at(k);
        m += std::polar(1.0, jointflow::accel_angle(d, old, old_t, old_s) -
                                 jointflow::accel_angle(d, u.params, s_.basis_t, s_.basis_s));
      }
      if (std::abs(m) > 0.0) s_.acc_offset += std::arg(m);
    }
  }
  s_.current = u.params;
  s_.has_params = true;
  s_.version = u.version;
  if (u.status == FitStatus::SlipRefit && u.slip_sample >= 0)
    reanchor_after_slip(u.slip_sample, u.fit_first_sample);
}

// After a slip the old parameters were wrong from the slip on, so the gyro angle and the
// accelerometer zero since then cannot be trusted. The joint angle itself is continuous, and the
// output just before the slip was right: re-integrate the gyro angle from there with the new
// parameters over the buffered samples, and choose the accelerometer offset that makes the new
// accelerometer angle agree with it on the post-slip samples. The output then keeps its pre-slip
// zero, up to the gyro drift over a few seconds.
void AngleFusion::reanchor_after_slip(std::int64_t slip_sample, std::uint64_t fit_first) {
  if (slip_sample < 1 || !s_.any_output) return;
  const std::uint64_t ks = static_cast<std::uint64_t>(slip_sample);
  if (ks - 1 < s_.history.first_available() || ks > s_.last_index) return;
  const double a0 = s_.out_angle[(ks - 1) % s_.out_angle.size()];
  if (!std::isfinite(a0)) return;
  double g = a0;
  double prev_rate = relative_rate(s_.history.at(ks - 1).s, s_.current);
  double prev_t = s_.history.at(ks - 1).s.t;
  std::complex<double> mean_diff(0.0, 0.0);
  double raw_prev = 0.0;
  bool first = true;
  for (std::uint64_t k = ks; k <= s_.last_index; ++k) {
    const DerivedSample& d = s_.history.at(k);
    const double rate = relative_rate(d.s, s_.current);
    g += 0.5 * (rate + prev_rate) * (d.s.t - prev_t);
    prev_rate = rate;
    prev_t = d.s.t;
    const double raw = accel_angle(d);
    raw_prev = first ? raw : unwrap_near(raw, raw_prev);
    first = false;
    if (k >= fit_first) mean_diff += std::polar(1.0, g - raw_prev);
  }
  if (std::abs(mean_diff) == 0.0) return;
  const double offset = std::arg(mean_diff);
  s_.gyro_angle = g;
  s_.prev_rate = prev_rate;
  s_.prev_t = prev_t;
  s_.acc_offset = offset;
  s_.acc_angle = unwrap_near(raw_prev + offset, g);
  s_.acc_offset += s_.acc_angle - (raw_prev + offset);  // keep the unwrapped branch
  s_.ckf.set_estimate(0.0);
}

void AngleFusion::try_settle_zero(double t_now) {
  if (!p_.zero.enabled || s_.zero_settled || t_now < p_.zero.t1) return;
  // Mean angle over [t0, t1]: the fused output where it existed, otherwise the accelerometer
  // angle recomputed with the current parameters from the buffered samples.
  double sum = 0.0;
  std::size_t n = 0;
  bool all_output = true;
  for (std::uint64_t k = s_.history.first_available(); k <= s_.last_index; ++k) {
    const DerivedSample& d = s_.history.at(k);
    if (d.s.t < p_.zero.t0 || d.s.t > p_.zero.t1) continue;
    if (!std::isfinite(s_.out_angle[k % s_.out_angle.size()])) all_output = false;
  }
  double ref = s_.acc_angle;
  for (std::uint64_t k = s_.history.first_available(); k <= s_.last_index; ++k) {
    const DerivedSample& d = s_.history.at(k);
    if (d.s.t < p_.zero.t0 || d.s.t > p_.zero.t1) continue;
    double a = 0.0;
    if (all_output) {
      a = s_.out_angle[k % s_.out_angle.size()];
    } else {
      a = unwrap_near(accel_angle(d) + s_.acc_offset, ref);
    }
    sum += a;
    ++n;
  }
  if (n == 0) {
    if (t_now > p_.zero.t1) s_.zero_settled = true;  // the interval is gone: nothing to settle on
    return;
  }
  s_.zero_offset = p_.zero.angle_deg * M_PI / 180.0 - sum / static_cast<double>(n);
  s_.zero_settled = true;
}

}  // namespace jointflow
