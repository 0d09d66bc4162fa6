#include "jointflow/fusion.hpp"

#include <cmath>
#include <complex>
#include <string>
#include <utility>

#include "jointflow/accel_angle.hpp"
#include "jointflow/position_model.hpp"

namespace jointflow {

namespace {
// Rotation by the small rotation vector v (rad): one gyro step, |v| = |w| dt, a few 0.01 rad.
// Second-order series of exp(v/2) (error ~|v|^3/48, 1e-6 rad a step); the caller normalises.
// No sin/cos: this runs twice per sample on the throughput path.
Eigen::Quaterniond rotation_increment(const Vec3& v) {
  const Vec3 h = 0.5 * v;
  return Eigen::Quaterniond(1.0 - 0.5 * h.squaredNorm(), h.x(), h.y(), h.z());
}
}  // namespace

namespace {
constexpr double kGravity = 9.81;  // m/s^2
}  // namespace

std::string status_label(const AngleOutput& a) { return angle_status_label(a.status, a.lost_sensors); }

const std::vector<ParamRange>& fusion_param_ranges() {
  static const std::vector<ParamRange> t = {
      {"ckf_q", 1e-12, 1e6, "rad^2"},
      {"ckf_r", 1e-12, 1e6, "rad^2"},
      {"ckf_p0", 1e-12, 1e6, ""},
      {"ckf_dt_ref_s", 0, 1, "s"},
      {"min_in_plane_acc", 1e-3, 160, "m/s^2"},
      {"adaptive_r_tau_s", 0, 3600, "s"},
      {"acc_smoothing_s", 0, 5, "s"},
      {"warm_up_s", 0, 600, "s"},
      {"history", 64, 500000, "samples"},
      {"history_s", 1, 600, "s"},
  };
  return t;
}

Status validate(const FusionParams& p) {
  const std::pair<const char*, double> values[] = {
      {"ckf_q", p.ckf_q},
      {"ckf_r", p.ckf_r},
      {"ckf_p0", p.ckf_p0},
      {"ckf_dt_ref_s", p.ckf_dt_ref_s},
      {"min_in_plane_acc", p.min_in_plane_acc},
      {"adaptive_r_tau_s", p.adaptive_r_tau_s},
      {"acc_smoothing_s", p.acc_smoothing_s},
      {"warm_up_s", p.warm_up_s}};
  for (const auto& [name, v] : values) {
    const ParamRange* r = find_range(fusion_param_ranges(), name);
    if (!r) return Status::invalid(std::string("internal: no range for ") + name);
    if (Status st = check_range(*r, v); !st) return st;
  }
  // history 0 = history_s at the data's rate (checked below).
  if (p.history != 0)
    if (Status st = check_range(*find_range(fusion_param_ranges(), "history"), double(p.history)); !st) return st;
  if (!(p.ckf_q > 0 && p.ckf_r > 0 && p.ckf_p0 > 0)) return Status::invalid("complementary filter q, r, p0 must be > 0");
  if (!(p.ckf_dt_ref_s >= 0)) return Status::invalid("ckf_dt_ref_s must be >= 0 s");
  if (!(p.min_in_plane_acc > 0)) return Status::invalid("min_in_plane_acc must be > 0 m/s^2");
  if (!(p.adaptive_r_tau_s >= 0)) return Status::invalid("adaptive_r_tau_s must be >= 0 s");
  if (!(p.acc_smoothing_s >= 0 && p.acc_smoothing_s <= 5.0))
    return Status::invalid("acc_smoothing_s must be in [0, 5] s (got " + std::to_string(p.acc_smoothing_s) + ")");
  if (p.history != 0 && p.history < 64) return Status::invalid("history must be >= 64 samples, or 0 for history_s");
  if (p.history == 0 && !(p.history_s >= 1.0 && p.history_s <= 600.0))
    return Status::invalid("history_s must be in [1, 600] s (got " + std::to_string(p.history_s) + ")");
  return Status::ok();
}

namespace {
constexpr int kMinAutoHistory = 2048;  // samples, the former fixed default
}  // namespace

AngleFusion::AngleFusion(const FusionParams& params, const JointZero& zero)
    : p_(params),
      zero_(zero),
      state_(static_cast<std::size_t>(params.history > 0 ? std::max(params.history, 64) : kMinAutoHistory), params.ckf_q,
         params.ckf_r, params.ckf_p0) {
  state_.standing = StillSpanDetector(zero_.standing);
}

// history == 0: once the rate is known, grow the rings to history_s (never below 2048). Only the
// first few samples exist then, and no parameters (no boundary falls before the rate is known).
void AngleFusion::size_history(double rate_hz) {
  if (p_.history > 0) return;
  const std::size_t want = static_cast<std::size_t>(samples_for(p_.history_s, rate_hz, kMinAutoHistory));
  if (want <= state_.history.capacity()) return;
  SampleWindow grown(want);
  if (state_.any_output)
    for (std::uint64_t k = state_.history.first_available(); k <= state_.last_index; ++k) grown.append(state_.history.at(k));
  std::vector<double> angles(want, std::numeric_limits<double>::quiet_NaN());
  if (state_.any_output)
    for (std::uint64_t k = state_.history.first_available(); k <= state_.last_index; ++k)
      angles[k % want] = state_.out_angle[k % state_.out_angle.size()];
  state_.history = std::move(grown);
  state_.out_angle = std::move(angles);
}

Status AngleFusion::request_zero(const ZeroCommand& c) {
  if (const Status v = validate(c); !v) {
    ++state_.commands_rejected;
    return v;
  }
  // Keep the queue in apply order (a stable insert: equal indices keep their arrival order).
  auto it = state_.pending_commands.end();
  while (it != state_.pending_commands.begin() && (it - 1)->apply_index > c.apply_index) --it;
  if (state_.pending_commands.size() >= 64) {
    ++state_.commands_rejected;
    return Status::invalid("too many zero commands pending (64)");
  }
  state_.pending_commands.insert(it, c);
  return Status::ok();
}

std::optional<AngleOutput> AngleFusion::push(const ImuPairSample& sample) {
  if (!state_.rate.ready()) {
    state_.rate.push(sample.t);
    if (state_.rate.ready()) size_history(state_.rate.rate_hz());
  }
  const std::optional<DerivedSample> d = state_.delay.push(sample);
  if (!d) return std::nullopt;
  return process(*d);
}

std::vector<AngleOutput> AngleFusion::finish() {
  if (!state_.rate.ready()) state_.rate.finish();
  std::vector<AngleOutput> out;
  for (const DerivedSample& d : state_.delay.finish()) out.push_back(process(d));
  return out;
}

std::optional<AngleOutput> AngleFusion::finish_next() {
  if (state_.pending_tail.empty() && !state_.tail_taken) {
    if (!state_.rate.ready()) state_.rate.finish();
    state_.pending_tail = state_.delay.finish();
    state_.tail_taken = true;
  }
  if (state_.tail_pos >= state_.pending_tail.size()) return std::nullopt;
  return process(state_.pending_tail[state_.tail_pos++]);
}

double AngleFusion::accel_angle(const DerivedSample& d) const {
  return jointflow::accel_angle(d, state_.current, state_.basis_t, state_.basis_s);
}

// One sample through the complementary filter: the accelerometer's and the gyro's angle, the
// filter's measurement (smoothed or not), its noise, the update, then the zero and the output.
AngleOutput AngleFusion::process(const DerivedSample& d) {
  state_.history.append(d);
  AngleOutput o;
  o.index = d.index;
  o.t = d.pair.t;
  state_.last_index = d.index;
  state_.any_output = true;
  // Standing detection runs from the first sample on, so a stand before the first fit counts.
  if (zero_.standing.enabled && !state_.standing_done) state_.standing.push(d);
  if (!state_.has_params) {
    state_.out_angle[d.index % state_.out_angle.size()] = std::numeric_limits<double>::quiet_NaN();
    apply_pending_commands(d.index, d.pair.t);  // refused: there is no angle to zero yet
    o.status = decide_angle_status(status_inputs());  // initialising
    return o;
  }
  const double fused = filter_sample(d);
  state_.out_angle[d.index % state_.out_angle.size()] = fused;
  // Lowest precedence first, so a higher zero settling at the same sample has the last word.
  try_settle_standing();
  try_settle_zero(d.pair.t);
  apply_pending_commands(d.index, d.pair.t);
  fill_output(o, fused);
  return o;
}

AngleFusion::SampleAngles AngleFusion::sample_angles(const DerivedSample& d) const {
  SampleAngles a;
  a.rate = relative_rate(d.pair, state_.current);
  a.at = joint_centre_acceleration(d.pair.acc_t, d.pair.gyr_t, d.dgyr_t, state_.current.o_t);
  a.as = joint_centre_acceleration(d.pair.acc_s, d.pair.gyr_s, d.dgyr_s, state_.current.o_s);
  const Eigen::Vector2d ut = state_.basis_t.project(a.at), us = state_.basis_s.project(a.as);
  a.in_plane = std::min(ut.norm(), us.norm());
  a.raw = signed_plane_angle(ut, us);
  return a;
}

// The filter's steps for one sample with the parameters in use (the angles, the smoothed
// measurement, R, the update, the uncertainty); returns the fused angle (before the zero offset).
// process() and warm_up() share it, so the warm-up is the live filter exactly.
double AngleFusion::filter_sample(const DerivedSample& d) {
  const SampleAngles a = sample_angles(d);
  const double step_dt = advance_angles(d, a);
  const FilterMeasurement m = filter_measurement(d, a, step_dt);
  const double fused = state_.gyro_angle + filter_step(d, m, step_dt);
  // The plane bases' coordinates of one vector differ by the raw accelerometer angle, which the
  // fused angle tracks up to acc_offset.
  state_.uncertainty.across_axis(state_.basis_t.project(d.pair.gyr_t), state_.basis_s.project(d.pair.gyr_s),
                                 fused - state_.acc_offset, step_dt);
  return fused;
}

// Integrates the gyro angle (trapezoid, trap 6) and unwraps the accelerometer angle; returns the
// step (s, 0 at the first sample with parameters).
double AngleFusion::advance_angles(const DerivedSample& d, const SampleAngles& a) {
  if (state_.have_prev) {
    state_.gyro_angle += trapezoid_step(a.rate, state_.prev_rate, d.pair.t - state_.prev_t);
    // Unwrap next to the current estimate, not next to the previous accelerometer angle: when the
    // in-plane acceleration passes near zero the raw angle spins, and following it would leave
    // the accelerometer angle a full turn off.
    state_.acc_angle = unwrap_near(a.raw + state_.acc_offset, state_.gyro_angle + state_.ckf.estimate());
  } else {
    state_.gyro_angle = 0.0;
    state_.acc_angle = a.raw + state_.acc_offset;
    state_.have_prev = true;
    // The paper starts the filter at x0 = 0, i.e. the output at the arbitrary gyro-angle zero,
    // and lets it converge (a 10 deg transient on the RING recording). Start at the first
    // accelerometer angle instead; P0 still lets the next measurements correct it.
    state_.ckf.set_estimate(state_.acc_angle - state_.gyro_angle);
    state_.uncertainty.restart(state_.ckf.variance());
  }
  const double step_dt = state_.have_prev ? d.pair.t - state_.prev_t : 0.0;
  state_.prev_rate = a.rate;
  state_.prev_t = d.pair.t;
  return step_dt;
}

// The filter's measurement: the accelerometer angle and the gyro angle at the same instant,
// either this sample (smooth_len 1) or the centre of the smoothing span.
AngleFusion::FilterMeasurement AngleFusion::filter_measurement(const DerivedSample& d, const SampleAngles& a,
                                                               double step_dt) {
  FilterMeasurement m;
  m.z_acc = state_.acc_angle;
  m.z_gyro = state_.gyro_angle;
  m.in_plane = a.in_plane;
  if (state_.smooth_len > 1) {
    smooth_push(d, a.at, a.as, state_.gyro_angle, step_dt);
    m.available = smoothed_measurement(&m.z_acc, &m.z_gyro, &m.in_plane);
    // The filter starts at the first single-sample angle (advance_angles); restart it at the
    // first smoothed one, which is what it tracks from then on.
    if (m.available && !state_.smooth_started) {
      state_.ckf.set_estimate(m.z_acc - m.z_gyro);
      state_.smooth_started = true;
    }
  }
  return m;
}

// Q per step scaled by (dt / ckf_dt_ref_s)^2: the filter's time constant (~dt sqrt(R/Q)) is then
// the same in seconds at any sample rate; the paper's Q is for 10 ms steps.
double AngleFusion::step_noise(double step_dt) const {
  if (!(step_dt > 0.0 && p_.ckf_dt_ref_s > 0.0)) return p_.ckf_q;
  const double ratio = std::min(step_dt, 1.0) / p_.ckf_dt_ref_s;  // a gap counts as at most 1 s
  return p_.ckf_q * ratio * ratio;
}

// The accelerometer angle's noise R for this measurement. The angle of a vector of length m
// measured with noise s has noise s/m: trust the accelerometer angle less when the in-plane
// acceleration is small (a near-vertical axis, free fall); R is the paper's at 1 g. Adaptive R:
// the observed spread of the innovation (soft-tissue accelerations can make the accelerometer
// angle far noisier than the paper's R assumes), an exponential average.
double AngleFusion::measurement_noise(const DerivedSample& d, const FilterMeasurement& m) {
  const double scale = kGravity / std::max(m.in_plane, p_.min_in_plane_acc);
  double r = p_.ckf_r * scale * scale;
  const double innov = m.z_acc - m.z_gyro - state_.ckf.estimate();
  if (p_.adaptive_r_tau_s > 0.0 && state_.have_innov) {
    const double a = std::min(1.0, (d.pair.t - state_.last_innov_t) / p_.adaptive_r_tau_s);
    state_.innov_var += a * (innov * innov - state_.innov_var);
  } else if (!state_.have_innov) {
    state_.innov_var = 0.0;
    state_.have_innov = true;
  }
  state_.last_innov_t = d.pair.t;
  if (p_.adaptive_r_tau_s > 0.0) r = std::max(r, state_.innov_var);
  return r;
}

// The filter's update with the measurement, or its prediction without one; returns its estimate
// (fused angle minus gyro angle).
double AngleFusion::filter_step(const DerivedSample& d, const FilterMeasurement& m, double step_dt) {
  const double step_q = step_noise(step_dt);
  if (!m.available) return state_.ckf.predict(step_q);
  const double r = measurement_noise(d, m);
  const double dx = state_.ckf.update(m.z_acc - m.z_gyro, r, step_q);
  state_.uncertainty.correct(state_.ckf.gain(), m.z_acc - m.z_gyro, step_dt);
  return dx;
}

void AngleFusion::fill_output(AngleOutput& o, double fused) const {
  o.angle = fused + state_.zero_offset;
  o.angle_gyro = state_.gyro_angle + state_.zero_offset;
  o.angle_acc = state_.acc_angle + state_.zero_offset;
  o.sigma = state_.uncertainty.sigma();
  o.params_version = state_.version;
  o.zero_settled = state_.zero_settled;
  o.zero_source = state_.zero_source;
  o.status = decide_angle_status(status_inputs());
}

AngleStatusInputs AngleFusion::status_inputs() const {
  AngleStatusInputs in;
  in.has_params = state_.has_params;
  in.fit_status = state_.fit_status;
  in.freshness = state_.params_freshness;
  return in;
}

void AngleFusion::adopt(const ParamsUpdate& u) {
  if (!u.has_params) return;
  state_.fit_status = u.status;
  if (state_.has_params && u.version == state_.version) return;  // same parameters (held window, check)
  if (!state_.has_params) {
    state_.basis_t = PlaneBasis::initial(u.params.j_t);
    state_.basis_s = PlaneBasis::initial(u.params.j_s);
  } else {
    // Carry the plane basis over so the accelerometer angle keeps its zero (trap 5), then remove
    // what is left of the jump: the mean difference between the old and the new accelerometer
    // angle over the fitted samples still in the history.
    const JointParams old = state_.current;
    const PlaneBasis old_t = state_.basis_t, old_s = state_.basis_s;
    const bool slip = u.status == FitStatus::SlipRefit && u.slip_sample >= 0;
    if (slip && u.slip_sample != state_.slip_sample) {  // a new slip: remember what was before it
      state_.slip_sample = u.slip_sample;
      state_.pre_slip = old;
      state_.pre_slip_t = old_t;
      state_.pre_slip_s = old_s;
      state_.pre_slip_acc_offset = state_.acc_offset;
    }
    // After a slip: turn the pre-slip basis with the sensor (PlaneBasis::rotated_to), which keeps
    // the accelerometer angle's zero through the slip; each refit of the same slip turns it
    // again from the pre-slip basis with its better axes.
    if (slip) {
      state_.basis_t = state_.pre_slip_t.rotated_to(state_.pre_slip.j_t, u.params.j_t);
      state_.basis_s = state_.pre_slip_s.rotated_to(state_.pre_slip.j_s, u.params.j_s);
      state_.acc_offset = state_.pre_slip_acc_offset;
    } else {
      state_.basis_t = state_.basis_t.carried_to(u.params.j_t);
      state_.basis_s = state_.basis_s.carried_to(u.params.j_s);
    }
    if (!slip && state_.any_output) {
      std::complex<double> m(0.0, 0.0);
      const std::uint64_t first = std::max<std::uint64_t>(u.fit_first_sample, state_.history.first_available());
      for (std::uint64_t k = first; k <= std::min<std::uint64_t>(u.fit_last_sample, state_.last_index); ++k) {
        const DerivedSample& d = state_.history.at(k);
        m += std::polar(1.0, jointflow::accel_angle(d, old, old_t, old_s) -
                                 jointflow::accel_angle(d, u.params, state_.basis_t, state_.basis_s));
      }
      if (std::abs(m) > 0.0) state_.acc_offset += std::arg(m);
    }
  }
  const bool first = !state_.has_params;
  state_.current = u.params;
  state_.has_params = true;
  state_.version = u.version;
  if (first) {
    state_.smooth_len = smoothing_length();
    if (p_.warm_up_s > 0.0) {
      warm_up();
    } else if (state_.smooth_len > 1) {
      smooth_prefill();
    }
  } else if (state_.smooth_len > 1) {
    smooth_recompute();  // the buffered accelerations depend on o
  }
  if (u.status == FitStatus::SlipRefit && u.slip_sample >= 0) {
    reanchor_after_slip(u.slip_sample, u.fit_first_sample);
    state_.standing_valid = false;  // the sensors moved on the limb: the kept pose no longer applies
  } else if (!first && state_.zero_source == ZeroSource::Standing && state_.standing_valid) {
    // New parameters: the jump removal above keeps the zero only up to the fit's error; the kept
    // standing span gives it exactly for these parameters (its accelerometer angle is exact while
    // still), so take the zero from it again.
    const std::vector<DerivedSample>& kept = state_.standing.samples();
    double sum = 0.0;
    for (const DerivedSample& d : kept) sum += unwrap_near(accel_angle(d) + state_.acc_offset, state_.acc_angle);
    state_.zero_offset = zero_.standing.angle_deg * M_PI / 180.0 - sum / static_cast<double>(kept.size());
  }
}

// After a slip the old parameters were wrong from the slip on, so the gyro angle since then
// cannot be trusted. The joint angle itself is continuous, and the output just before the slip
// was right: re-integrate the gyro angle from there with the new parameters over the buffered
// samples. The accelerometer angle keeps its zero by itself (the plane basis turned with the
// sensor, PlaneBasis::rotated_to), so it stays the reference: the filter restarts at the mean
// difference between it and the re-integrated gyro angle over the post-slip samples.
//
// The former re-anchoring did the opposite: it moved the accelerometer zero onto the re-integrated
// gyro angle, which carries the error of integrating through the slip motion with parameters
// that are right only after it, and of 1-2 s of single-sample accelerometer angles (tens of
// degrees off under soft-tissue wobble); that error then stayed in the zero for good (issue 13:
// 1.3-2.7 deg). The difference is taken from the angle the filter tracks (the gyro-compensated
// mean over acc_smoothing_s), replayed over the post-slip samples, which also leaves the
// smoothing span filled with samples integrated with the new parameters.
void AngleFusion::reanchor_after_slip(std::int64_t slip_sample, std::uint64_t fit_first) {
  if (slip_sample < 1 || !state_.any_output) return;
  const std::uint64_t ks = static_cast<std::uint64_t>(slip_sample);
  if (ks - 1 < state_.history.first_available() || ks > state_.last_index) return;
  const double a0 = state_.out_angle[(ks - 1) % state_.out_angle.size()];
  if (!std::isfinite(a0)) return;
  const bool smooth = state_.smooth_len > 1;
  double g = a0;
  double prev_rate = relative_rate(state_.history.at(ks - 1).pair, state_.current);
  double prev_t = state_.history.at(ks - 1).pair.t;
  std::complex<double> mean_diff(0.0, 0.0);  // of accelerometer angle - gyro angle
  double raw_last = 0.0;
  if (smooth) state_.smooth_count = 0;  // smooth_push resets the span's frames and sums
  for (std::uint64_t k = ks; k <= state_.last_index; ++k) {
    const DerivedSample& d = state_.history.at(k);
    const double rate = relative_rate(d.pair, state_.current);
    const double dt = d.pair.t - prev_t;
    g += trapezoid_step(rate, prev_rate, dt);
    prev_rate = rate;
    prev_t = d.pair.t;
    raw_last = accel_angle(d);
    if (smooth) {
      smooth_push(d, joint_centre_acceleration(d.pair.acc_t, d.pair.gyr_t, d.dgyr_t, state_.current.o_t),
                  joint_centre_acceleration(d.pair.acc_s, d.pair.gyr_s, d.dgyr_s, state_.current.o_s), g, dt);
      double z_raw = 0.0, z_gyro = 0.0;
      if (smoothed_raw(&z_raw, &z_gyro, fit_first)) mean_diff += std::polar(1.0, z_raw + state_.acc_offset - z_gyro);
    } else if (k >= fit_first) {
      mean_diff += std::polar(1.0, raw_last + state_.acc_offset - g);
    }
  }
  if (std::abs(mean_diff) == 0.0) return;
  const double dx = std::arg(mean_diff);
  state_.gyro_angle = g;
  state_.prev_rate = prev_rate;
  state_.prev_t = prev_t;
  state_.acc_angle = unwrap_near(raw_last + state_.acc_offset, g + dx);
  state_.ckf.set_estimate(dx);
}

// The smoothed accelerometer angle without the offset and the gyro angle at the span's centre,
// when the span is full and its centre sample is at or after `from`.
bool AngleFusion::smoothed_raw(double* raw, double* gyro, std::uint64_t from) const {
  const std::size_t len = state_.smooth_len;
  if (state_.smooth_count < len) return false;
  const auto& centre = state_.smooth_ring[(state_.smooth_count - 1 - len / 2) % len];
  if (centre.index < from) return false;
  const double n = static_cast<double>(len);
  const Eigen::Vector2d mt = state_.basis_t.project(centre.qt.conjugate() * state_.sum_at / n);
  const Eigen::Vector2d ms = state_.basis_s.project(centre.qs.conjugate() * state_.sum_as / n);
  *raw = signed_plane_angle(mt, ms);
  *gyro = centre.gyro_angle;
  return true;
}

// Appends one sample to the smoothing span: its orientation since the span's reset (gyro
// integration, midpoint rate) and its joint-centre accelerations turned into the reset frames.
// dt: s, since the previous sample (unused for the first sample after a reset).
void AngleFusion::smooth_push(const DerivedSample& d, const Vec3& at, const Vec3& as, double gyro_angle,
                              double dt) {
  const std::size_t len = state_.smooth_len;
  if (state_.smooth_count > 0) {
    state_.qt = (state_.qt * rotation_increment(0.5 * (d.pair.gyr_t + state_.prev_gyr_t) * dt)).normalized();
    state_.qs = (state_.qs * rotation_increment(0.5 * (d.pair.gyr_s + state_.prev_gyr_s) * dt)).normalized();
  } else {
    state_.qt.setIdentity();
    state_.qs.setIdentity();
    state_.sum_at.setZero();
    state_.sum_as.setZero();
  }
  state_.prev_gyr_t = d.pair.gyr_t;
  state_.prev_gyr_s = d.pair.gyr_s;
  FusionState::SmoothEntry& slot = state_.smooth_ring[state_.smooth_count % len];
  if (state_.smooth_count >= len) {
    state_.sum_at -= slot.at;
    state_.sum_as -= slot.as;
  }
  slot.index = d.index;
  slot.at = state_.qt * at;
  slot.as = state_.qs * as;
  slot.qt = state_.qt;
  slot.qs = state_.qs;
  slot.gyro_angle = gyro_angle;
  state_.sum_at += slot.at;
  state_.sum_as += slot.as;
  ++state_.smooth_count;
}

// The accelerometer angle of the mean span vectors and the gyro angle, both at the span's centre
// sample; false until the span is full.
bool AngleFusion::smoothed_measurement(double* z_acc, double* z_gyro, double* in_plane) const {
  const std::size_t len = state_.smooth_len;
  if (state_.smooth_count < len) return false;
  const auto& centre = state_.smooth_ring[(state_.smooth_count - 1 - len / 2) % len];
  const double n = static_cast<double>(len);
  const Eigen::Vector2d mt = state_.basis_t.project(centre.qt.conjugate() * state_.sum_at / n);
  const Eigen::Vector2d ms = state_.basis_s.project(centre.qs.conjugate() * state_.sum_as / n);
  *in_plane = std::min(mt.norm(), ms.norm());
  *z_gyro = centre.gyro_angle;
  *z_acc = unwrap_near(signed_plane_angle(mt, ms) + state_.acc_offset, *z_gyro + state_.ckf.estimate());
  return true;
}

// First parameters: fill the span with the len - 1 buffered samples up to this boundary, with the
// gyro angle integrated through them, so the next sample completes it and the filter has a
// smoothed measurement at once.
void AngleFusion::smooth_prefill() {
  const std::size_t len = state_.smooth_len;
  state_.smooth_ring.assign(len, FusionState::SmoothEntry{});
  state_.smooth_count = 0;
  if (!state_.any_output) return;
  const std::uint64_t avail = state_.history.first_available();
  const std::uint64_t first = state_.last_index + 2 >= avail + len ? state_.last_index + 2 - len : avail;
  double g = 0.0, prev_rate = 0.0, prev_t = 0.0;
  for (std::uint64_t k = first; k <= state_.last_index; ++k) {
    const DerivedSample& d = state_.history.at(k);
    const double rate = relative_rate(d.pair, state_.current);
    const double dt = k > first ? d.pair.t - prev_t : 0.0;
    if (k > first) g += trapezoid_step(rate, prev_rate, dt);
    prev_rate = rate;
    prev_t = d.pair.t;
    smooth_push(d, joint_centre_acceleration(d.pair.acc_t, d.pair.gyr_t, d.dgyr_t, state_.current.o_t),
                joint_centre_acceleration(d.pair.acc_s, d.pair.gyr_s, d.dgyr_s, state_.current.o_s), g, dt);
  }
  if (state_.smooth_count == 0) return;
  // Continue the gyro angle from the prefilled samples.
  state_.gyro_angle = g;
  state_.prev_rate = prev_rate;
  state_.prev_t = prev_t;
  state_.have_prev = true;
  // The span is full with the next sample, whose smoothed measurement restarts the filter; until
  // then the single-sample angle of the last buffered sample is the reference for unwrapping.
  state_.ckf.set_estimate(accel_angle(state_.history.at(state_.last_index)) + state_.acc_offset - g);
}

// First parameters: run the filter over the newest warm_up_s of the history with them, exactly as
// process() would have (filter_sample), but without output:
// these samples had none and keep none (out_angle stays NaN, so the zero references that read
// past outputs still see them as not output). The filter then continues from that state.
void AngleFusion::warm_up() {
  if (!state_.any_output) return;
  state_.smooth_ring.assign(state_.smooth_len, FusionState::SmoothEntry{});
  state_.smooth_count = 0;
  state_.smooth_started = false;
  state_.have_prev = false;
  const std::uint64_t avail = state_.history.first_available();
  const double t_last = state_.history.at(state_.last_index).pair.t;
  std::uint64_t first = state_.last_index;
  while (first > avail && state_.history.at(first - 1).pair.t >= t_last - p_.warm_up_s) --first;
  for (std::uint64_t k = first; k <= state_.last_index; ++k) filter_sample(state_.history.at(k));
}

// New o: recompute the buffered joint-centre accelerations (the orientations and gyro angles do
// not depend on the parameters in use; the basis is applied when the mean is taken).
void AngleFusion::smooth_recompute() {
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(state_.smooth_count, state_.smooth_len));
  state_.sum_at.setZero();
  state_.sum_as.setZero();
  for (std::size_t i = 0; i < n; ++i) {
    FusionState::SmoothEntry& e = state_.smooth_ring[i];
    if (e.index < state_.history.first_available()) continue;
    const DerivedSample& d = state_.history.at(e.index);
    e.at = e.qt * joint_centre_acceleration(d.pair.acc_t, d.pair.gyr_t, d.dgyr_t, state_.current.o_t);
    e.as = e.qs * joint_centre_acceleration(d.pair.acc_s, d.pair.gyr_s, d.dgyr_s, state_.current.o_s);
    state_.sum_at += e.at;
    state_.sum_as += e.as;
  }
}

// Samples in the accelerometer mean: acc_smoothing_s at the sample interval seen so far, odd so
// the span has a centre sample; 1 when smoothing is off or the interval is unknown.
std::size_t AngleFusion::smoothing_length() const {
  if (!(p_.acc_smoothing_s > 0.0) || !state_.any_output) return 1;
  const std::uint64_t first = state_.history.first_available();
  if (state_.last_index <= first) return 1;
  const double dt = (state_.history.at(state_.last_index).pair.t - state_.history.at(first).pair.t) /
                    static_cast<double>(state_.last_index - first);
  if (!(dt > 0.0)) return 1;
  const auto half = static_cast<std::size_t>(std::lround(0.5 * p_.acc_smoothing_s / dt));
  return std::min<std::size_t>(2 * half + 1, state_.history.capacity() / 2 | 1);
}

double AngleFusion::span_mean_angle(const std::vector<const DerivedSample*>& span) const {
  bool all_output = true;
  for (const DerivedSample* d : span)
    if (d->index < state_.history.first_available() || !std::isfinite(state_.out_angle[d->index % state_.out_angle.size()]))
      all_output = false;
  const double ref = state_.acc_angle;
  double sum = 0.0;
  for (const DerivedSample* d : span)
    sum += all_output ? state_.out_angle[d->index % state_.out_angle.size()]
                      : unwrap_near(accel_angle(*d) + state_.acc_offset, ref);
  return sum / static_cast<double>(span.size());
}

void AngleFusion::set_zero(double angle_deg, double mean, ZeroSource source, double t0, double t1) {
  if (zero_precedence(source) < zero_precedence(state_.zero_source)) return;
  state_.zero_offset = angle_deg * M_PI / 180.0 - mean;
  state_.zero_source = source;
  state_.zero_t0 = t0;
  state_.zero_t1 = t1;
  state_.zero_deg = angle_deg;
}

void AngleFusion::try_settle_zero(double t_now) {
  if (!zero_.at.enabled || state_.zero_settled || t_now < zero_.at.t1) return;
  // Mean angle over [t0, t1]: the fused output where it existed, otherwise the accelerometer
  // angle recomputed with the current parameters from the buffered samples.
  std::vector<const DerivedSample*> span;
  for (std::uint64_t k = state_.history.first_available(); k <= state_.last_index; ++k) {
    const DerivedSample& d = state_.history.at(k);
    if (d.pair.t < zero_.at.t0 || d.pair.t > zero_.at.t1) continue;
    span.push_back(&d);
  }
  state_.zero_settled = true;
  if (span.empty()) return;  // the interval is gone (or had no samples): nothing to settle on
  set_zero(zero_.at.angle_deg, span_mean_angle(span), ZeroSource::ZeroAt, zero_.at.t0, zero_.at.t1);
}

// The first still span, once parameters exist: its samples were kept, so a stand before the
// first fit (or longer ago than the history) still counts.
void AngleFusion::try_settle_standing() {
  if (!zero_.standing.enabled || state_.standing_done || !state_.standing.found()) return;
  state_.standing_done = true;
  const std::vector<DerivedSample>& kept = state_.standing.samples();
  std::vector<const DerivedSample*> span;
  span.reserve(kept.size());
  for (const DerivedSample& d : kept) span.push_back(&d);
  set_zero(zero_.standing.angle_deg, span_mean_angle(span), ZeroSource::Standing, kept.front().pair.t, kept.back().pair.t);
}

void AngleFusion::apply_pending_commands(std::uint64_t index, double t_now) {
  while (!state_.pending_commands.empty() && state_.pending_commands.front().apply_index <= index) {
    const ZeroCommand c = state_.pending_commands.front();
    state_.pending_commands.erase(state_.pending_commands.begin());
    // The outputs of the last c.last_s seconds (this sample included), before the zero offset.
    double sum = 0.0, t_first = t_now;
    std::size_t n = 0;
    bool ok = state_.has_params;
    for (std::uint64_t k = state_.last_index + 1; ok && k-- > state_.history.first_available();) {
      const DerivedSample& d = state_.history.at(k);
      if (!(d.pair.t > t_now - c.last_s)) break;
      const double a = state_.out_angle[k % state_.out_angle.size()];
      if (!std::isfinite(a)) ok = false;
      sum += a;
      t_first = d.pair.t;
      ++n;
    }
    ZeroCommandOutcome out{c.id, false, index, t_first, t_now, c.angle_deg, c.last_s, {}};
    if (!ok || n == 0) {
      ++state_.commands_rejected;
      out.reason = state_.has_params ? "no angle output over the last " + std::to_string(c.last_s) + " s"
                                 : "no angle yet (the fitter has no parameters)";
      state_.command_outcomes.push_back(std::move(out));
      continue;
    }
    set_zero(c.angle_deg, sum / static_cast<double>(n), ZeroSource::Command, t_first, t_now);
    ++state_.commands_applied;
    out.applied = true;
    state_.command_outcomes.push_back(std::move(out));
  }
}

std::vector<ZeroCommandOutcome> AngleFusion::take_command_outcomes() {
  std::vector<ZeroCommandOutcome> out;
  out.swap(state_.command_outcomes);
  return out;
}

void AngleFusion::cancel_pending_commands(const std::string& reason) {
  for (const ZeroCommand& c : state_.pending_commands) {
    ++state_.commands_rejected;
    state_.command_outcomes.push_back({c.id, false, c.apply_index, 0.0, 0.0, c.angle_deg, c.last_s, reason});
  }
  state_.pending_commands.clear();
}

}  // namespace jointflow
