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
      history_(static_cast<std::size_t>(std::max(params.history, 64))),
      out_angle_(history_.capacity(), std::numeric_limits<double>::quiet_NaN()),
      ckf_(params.ckf_q, params.ckf_r, params.ckf_p0) {}

std::optional<AngleOutput> AngleFusion::push(const ImuPairSample& s) {
  const std::optional<DerivedSample> d = delay_.push(s);
  if (!d) return std::nullopt;
  return process(*d);
}

std::vector<AngleOutput> AngleFusion::finish() {
  std::vector<AngleOutput> out;
  for (const DerivedSample& d : delay_.finish()) out.push_back(process(d));
  return out;
}

std::optional<AngleOutput> AngleFusion::finish_next() {
  if (pending_tail_.empty() && !tail_taken_) {
    pending_tail_ = delay_.finish();
    tail_taken_ = true;
  }
  if (tail_pos_ >= pending_tail_.size()) return std::nullopt;
  return process(pending_tail_[tail_pos_++]);
}

double AngleFusion::accel_angle(const DerivedSample& d) const {
  return jointflow::accel_angle(d, jp_, basis_t_, basis_s_);
}

double AngleFusion::accel_angle_with_magnitude(const DerivedSample& d, double* in_plane) const {
  const Vec3 at = joint_centre_acceleration(d.s.acc_t, d.s.gyr_t, d.dgyr_t, jp_.o_t);
  const Vec3 as = joint_centre_acceleration(d.s.acc_s, d.s.gyr_s, d.dgyr_s, jp_.o_s);
  const Eigen::Vector2d ut = basis_t_.project(at), us = basis_s_.project(as);
  *in_plane = std::min(ut.norm(), us.norm());
  return signed_plane_angle(ut, us);
}

AngleOutput AngleFusion::process(const DerivedSample& d) {
  history_.append(d);
  AngleOutput o;
  o.index = d.index;
  o.t = d.s.t;
  last_index_ = d.index;
  any_output_ = true;
  if (!has_params_) {
    out_angle_[d.index % out_angle_.size()] = std::numeric_limits<double>::quiet_NaN();
    return o;
  }
  const double rate = relative_rate(d.s, jp_);
  double in_plane = 0.0;  // m/s^2, the smaller in-plane joint-centre acceleration
  const double raw = accel_angle_with_magnitude(d, &in_plane);
  if (have_prev_) {
    gyro_angle_ += 0.5 * (rate + prev_rate_) * (d.s.t - prev_t_);  // trapezoid (trap 6)
    // Unwrap next to the current estimate, not next to the previous accelerometer angle: when the
    // in-plane acceleration passes near zero the raw angle spins, and following it would leave
    // the accelerometer angle a full turn off.
    acc_angle_ = unwrap_near(raw + acc_offset_, gyro_angle_ + ckf_.estimate());
  } else {
    gyro_angle_ = 0.0;
    acc_angle_ = raw + acc_offset_;
    have_prev_ = true;
    // The paper starts the filter at x0 = 0, i.e. the output at the arbitrary gyro-angle zero,
    // and lets it converge (a 10 deg transient on the RING recording). Start at the first
    // accelerometer angle instead; P0 still lets the next measurements correct it.
    ckf_.set_estimate(acc_angle_ - gyro_angle_);
  }
  prev_rate_ = rate;
  prev_t_ = d.s.t;
  // The angle of a vector of length m measured with noise s has noise s/m: trust the
  // accelerometer angle less when the in-plane acceleration is small (a near-vertical axis,
  // free fall). R is the paper's at 1 g.
  const double scale = kGravity / std::max(in_plane, p_.min_in_plane_acc);
  double r = p_.ckf_r * scale * scale;
  // Adaptive R: the observed spread of the innovation (soft-tissue accelerations can make the
  // accelerometer angle far noisier than the paper's R assumes). Exponential average.
  const double innov = acc_angle_ - gyro_angle_ - ckf_.estimate();
  if (p_.adaptive_r_tau_s > 0.0 && have_innov_) {
    const double a = std::min(1.0, (d.s.t - last_innov_t_) / p_.adaptive_r_tau_s);
    innov_var_ += a * (innov * innov - innov_var_);
  } else if (!have_innov_) {
    innov_var_ = 0.0;
    have_innov_ = true;
  }
  last_innov_t_ = d.s.t;
  if (p_.adaptive_r_tau_s > 0.0) r = std::max(r, innov_var_);
  const double dx = ckf_.update(acc_angle_ - gyro_angle_, r);
  const double fused = gyro_angle_ + dx;
  out_angle_[d.index % out_angle_.size()] = fused;
  try_settle_zero(d.s.t);
  o.angle = fused + zero_offset_;
  o.angle_gyro = gyro_angle_ + zero_offset_;
  o.angle_acc = acc_angle_ + zero_offset_;
  o.params_version = version_;
  o.zero_settled = zero_settled_;
  switch (fit_status_) {
    case FitStatus::Held: o.status = AngleStatus::Held; break;
    case FitStatus::SlipRefit: o.status = AngleStatus::SlipRecovery; break;
    default: o.status = AngleStatus::Tracking; break;
  }
  if (stale_) o.status = AngleStatus::Stale;
  return o;
}

void AngleFusion::adopt(const ParamsUpdate& u) {
  if (!u.has_params) return;
  fit_status_ = u.status;
  if (has_params_ && u.version == version_) return;  // same parameters (held window, check)
  if (!has_params_) {
    basis_t_ = PlaneBasis::initial(u.params.j_t);
    basis_s_ = PlaneBasis::initial(u.params.j_s);
  } else {
    // Carry the plane basis over so the accelerometer angle keeps its zero (trap 5), then remove
    // what is left of the jump: the mean difference between the old and the new accelerometer
    // angle over the fitted samples still in the history.
    const JointParams old = jp_;
    const PlaneBasis old_t = basis_t_, old_s = basis_s_;
    basis_t_ = basis_t_.carried_to(u.params.j_t);
    basis_s_ = basis_s_.carried_to(u.params.j_s);
    if (!(u.status == FitStatus::SlipRefit && u.slip_sample >= 0) && any_output_) {
      std::complex<double> m(0.0, 0.0);
      const std::uint64_t first = std::max<std::uint64_t>(u.fit_first_sample, history_.first_available());
      for (std::uint64_t k = first; k <= std::min<std::uint64_t>(u.fit_last_sample, last_index_); ++k) {
        const DerivedSample& d = history_.at(k);
        m += std::polar(1.0, jointflow::accel_angle(d, old, old_t, old_s) -
                                 jointflow::accel_angle(d, u.params, basis_t_, basis_s_));
      }
      if (std::abs(m) > 0.0) acc_offset_ += std::arg(m);
    }
  }
  jp_ = u.params;
  has_params_ = true;
  version_ = u.version;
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
  if (slip_sample < 1 || !any_output_) return;
  const std::uint64_t ks = static_cast<std::uint64_t>(slip_sample);
  if (ks - 1 < history_.first_available() || ks > last_index_) return;
  const double a0 = out_angle_[(ks - 1) % out_angle_.size()];
  if (!std::isfinite(a0)) return;
  double g = a0;
  double prev_rate = relative_rate(history_.at(ks - 1).s, jp_);
  double prev_t = history_.at(ks - 1).s.t;
  std::complex<double> mean_diff(0.0, 0.0);
  double raw_prev = 0.0;
  bool first = true;
  for (std::uint64_t k = ks; k <= last_index_; ++k) {
    const DerivedSample& d = history_.at(k);
    const double rate = relative_rate(d.s, jp_);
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
  gyro_angle_ = g;
  prev_rate_ = prev_rate;
  prev_t_ = prev_t;
  acc_offset_ = offset;
  acc_angle_ = unwrap_near(raw_prev + offset, g);
  acc_offset_ += acc_angle_ - (raw_prev + offset);  // keep the unwrapped branch
  ckf_.set_estimate(0.0);
}

void AngleFusion::try_settle_zero(double t_now) {
  if (!p_.zero.enabled || zero_settled_ || t_now < p_.zero.t1) return;
  // Mean angle over [t0, t1]: the fused output where it existed, otherwise the accelerometer
  // angle recomputed with the current parameters from the buffered samples.
  double sum = 0.0;
  std::size_t n = 0;
  bool all_output = true;
  for (std::uint64_t k = history_.first_available(); k <= last_index_; ++k) {
    const DerivedSample& d = history_.at(k);
    if (d.s.t < p_.zero.t0 || d.s.t > p_.zero.t1) continue;
    if (!std::isfinite(out_angle_[k % out_angle_.size()])) all_output = false;
  }
  double ref = acc_angle_;
  for (std::uint64_t k = history_.first_available(); k <= last_index_; ++k) {
    const DerivedSample& d = history_.at(k);
    if (d.s.t < p_.zero.t0 || d.s.t > p_.zero.t1) continue;
    double a = 0.0;
    if (all_output) {
      a = out_angle_[k % out_angle_.size()];
    } else {
      a = unwrap_near(accel_angle(d) + acc_offset_, ref);
    }
    sum += a;
    ++n;
  }
  if (n == 0) {
    if (t_now > p_.zero.t1) zero_settled_ = true;  // the interval is gone: nothing to settle on
    return;
  }
  zero_offset_ = p_.zero.angle_deg * M_PI / 180.0 - sum / static_cast<double>(n);
  zero_settled_ = true;
}

}  // namespace jointflow
