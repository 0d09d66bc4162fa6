#include "jointflow/fitter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <initializer_list>
#include <numeric>
#include <utility>

#include "jointflow/accel_angle.hpp"
#include "jointflow/axis_model.hpp"
#include "jointflow/sign_resolution.hpp"

namespace jointflow {

const std::vector<ParamRange>& fitter_param_ranges() {
  static const std::vector<ParamRange> t = {
      {"window", 10, 100000, "samples"},
      {"order", 1, 100, "iterations"},
      {"hop", 0, 10000000, "samples"},
      {"ekf_q", 1e-12, 1e6, ""},
      {"ekf_r", 1e-12, 1e6, ""},
      {"ekf_p0", 1e-12, 1e6, ""},
      {"min_rel_improvement", 0, 1, ""},
      {"axial_weight", 0, 100, "rad/s per m/s^2"},
      {"axis_smoothing_s", 0, 5, "s"},
      {"refit_smoothing_s", 0, 5, "s"},
      {"check_every", 1, 100000, "samples"},
      {"min_gyro_rms", 0, 35, "rad/s"},
      {"min_axis_info", 0, 1e6, "(rad/s)^2"},
      {"max_rel_cost_j", 0, 10, ""},
      {"min_pos_info", 0, 1e6, ""},
      {"max_offset", 1e-3, 10, "m"},
      {"multistart_grid", 0, 64, "directions"},
      {"slip_ratio", 1, 1000, ""},
      {"slip_floor", 0, 35, "rad/s"},
      {"slip_blocks", 1, 1000, "blocks"},
      {"slip_axis_jump_deg", 0, 180, "deg"},
      {"slip_min_refit", 0, 100000, "samples"},
      {"slip_settle_s", 0, 5, "s"},
      {"flexion_sign", -1, 1, ""},
      {"window_s", 0.1, 120, "s"},
      {"check_s", 1e-3, 60, "s"},
      {"fit_stride", 0, 1000, "samples"},
      {"max_fit_rate_hz", 1, 100000, "Hz"},
  };
  return t;
}

namespace {
Status check_ranges(const std::vector<ParamRange>& table,
                    std::initializer_list<std::pair<const char*, double>> values, const char* prefix) {
  for (const auto& [name, v] : values) {
    const ParamRange* r = find_range(table, name);
    if (!r) return Status::invalid(std::string("internal: no range for ") + name);
    if (Status st = check_range(*r, v); !st) return Status::invalid(prefix + st.message());
  }
  return Status::ok();
}
}  // namespace

Status validate(const FitterParams& p) {
  // The table's ranges (shared with the config's documentation); window and check_every may be 0
  // (derived from window_s / check_s at the data's rate, checked below).
  if (Status st = check_ranges(fitter_param_ranges(),
                               {{"order", p.order},
                                {"hop", p.hop},
                                {"ekf_q", p.ekf_q},
                                {"ekf_r", p.ekf_r},
                                {"ekf_p0", p.ekf_p0},
                                {"min_rel_improvement", p.min_rel_improvement},
                                {"axial_weight", p.axial_weight},
                                {"axis_smoothing_s", p.axis_smoothing_s},
                                {"refit_smoothing_s", p.refit_smoothing_s},
                                {"min_gyro_rms", p.min_gyro_rms},
                                {"min_axis_info", p.min_axis_info},
                                {"max_rel_cost_j", p.max_rel_cost_j},
                                {"min_pos_info", p.min_pos_info},
                                {"max_offset", p.max_offset},
                                {"multistart_grid", p.multistart_grid},
                                {"slip_ratio", p.slip_ratio},
                                {"slip_floor", p.slip_floor},
                                {"slip_blocks", p.slip_blocks},
                                {"slip_axis_jump_deg", p.slip_axis_jump_deg},
                                {"slip_min_refit", p.slip_min_refit},
                                {"slip_settle_s", p.slip_settle_s},
                                {"flexion_sign", p.flexion_sign},
                                {"fit_stride", p.fit_stride}},
                               "");
      !st)
    return st;
  if (p.fit_stride == 0)
    if (Status st = check_ranges(fitter_param_ranges(), {{"max_fit_rate_hz", p.max_fit_rate_hz}}, ""); !st) return st;
  if (p.window != 0)
    if (Status st = check_ranges(fitter_param_ranges(), {{"window", p.window}}, ""); !st) return st;
  if (p.check_every != 0)
    if (Status st = check_ranges(fitter_param_ranges(), {{"check_every", p.check_every}}, ""); !st) return st;
  if (p.window != 0 && p.window < 10)
    return Status::invalid("window must be >= 10 samples, or 0 for window_s at the data's rate (got " +
                           std::to_string(p.window) + ")");
  if (p.window == 0 && !(p.window_s >= 0.1 && p.window_s <= 120.0))
    return Status::invalid("window_s must be in [0.1, 120] s (got " + std::to_string(p.window_s) + ")");
  if (p.order < 1) return Status::invalid("order must be >= 1 (got " + std::to_string(p.order) + ")");
  if (p.hop < 0) return Status::invalid("hop must be >= 0 (got " + std::to_string(p.hop) + ")");
  if (p.window > 0 && p.hop > p.window * 100) return Status::invalid("hop is more than 100 windows");
  if (p.check_every < 0) return Status::invalid("check_every must be >= 1, or 0 for check_s at the data's rate");
  if (p.check_every == 0 && !(p.check_s > 0.0 && p.check_s <= 60.0))
    return Status::invalid("check_s must be in (0, 60] s (got " + std::to_string(p.check_s) + ")");
  // Until the rate is known no boundary may fall: a grid derived from the rate has at least
  // kRateProbeSamples samples per block, and so must any given block when the window is derived.
  if (needs_rate(p) && p.hop > 0 && p.hop < kRateProbeSamples)
    return Status::invalid("hop below " + std::to_string(kRateProbeSamples) +
                           " samples needs window and check_every given in samples");
  if (needs_rate(p) && p.check_every > 0 && p.check_every < kRateProbeSamples)
    return Status::invalid("check_every below " + std::to_string(kRateProbeSamples) +
                           " samples needs the window given in samples");
  if (!(p.ekf_q > 0 && p.ekf_r > 0 && p.ekf_p0 > 0)) return Status::invalid("EKF q, r, p0 must be > 0");
  if (p.flexion_sign < -1 || p.flexion_sign > 1) return Status::invalid("flexion_sign must be -1, 0 or +1");
  if (!(p.slip_settle_s >= 0.0 && p.slip_settle_s <= 5.0)) return Status::invalid("slip_settle_s must be in [0, 5] s");
  if (p.slip_min_refit < 0) return Status::invalid("slip_min_refit must be >= 0 samples");
  if (p.slip_min_refit == 0 && !(p.slip_min_refit_s > 0.0 && p.slip_min_refit_s <= 60.0))
    return Status::invalid("slip_min_refit_s must be in (0, 60] s");
  if (!(p.fast_start_s >= 0.0 && p.fast_start_s <= 120.0)) return Status::invalid("fast_start_s must be in [0, 120] s");
  if (!(p.fast_start_min_info >= 0.0)) return Status::invalid("fast_start_min_info must be >= 0");
  if (p.warm_start.enabled) {
    const JointParams& w = p.warm_start.params;
    if (!(std::abs(w.j_t.norm() - 1.0) < 1e-9 && std::abs(w.j_s.norm() - 1.0) < 1e-9 && w.o_t.allFinite() &&
          w.o_s.allFinite() && w.o_t.cwiseAbs().maxCoeff() <= p.max_offset && w.o_s.cwiseAbs().maxCoeff() <= p.max_offset &&
          std::isfinite(p.warm_start.cost_j) && p.warm_start.cost_j >= 0.0))
      return Status::invalid("warm start parameters: axes must be unit, |o_i| <= max_offset, cost_j finite >= 0");
  }
  return Status::ok();
}

std::string window_duration_advice(int window, double rate_hz) {
  if (!(rate_hz > 0.0) || window <= 0) return {};
  const double seconds = window / rate_hz;
  if (seconds >= 3.5 && seconds <= 30.0) return {};
  const int suggested = static_cast<int>(std::lround(5.0 * rate_hz));
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "window %d samples lasts %.2f s at %.0f Hz; the paper's 500 samples are 5 s at 100 Hz: "
                "consider window %d (5 s)",
                window, seconds, rate_hz, suggested);
  return buf;
}

bool needs_rate(const FitterParams& p) { return p.window == 0 || p.check_every == 0; }

namespace {
// The divisor of n (>= min_d) nearest to target; n itself when none is >= min_d.
int divisor_near(int n, int target, int min_d) {
  int best = n;
  for (int d = min_d; d <= n; ++d)
    if (n % d == 0 && std::abs(d - target) < std::abs(best - target)) best = d;
  return best;
}
}  // namespace

FitterParams resolved_for_rate(const FitterParams& given, double rate_hz) {
  FitterParams p = given;
  const bool grid_from_rate = p.check_every == 0;
  if (grid_from_rate) p.check_every = samples_for(p.check_s, rate_hz, kRateProbeSamples);
  if (p.window == 0) {
    // Whole check blocks, so that every scheduled window ends on the grid.
    const long blocks = std::max(1L, std::lround(p.window_s * rate_hz / p.check_every));
    p.window = static_cast<int>(std::max(10L, std::min(blocks * p.check_every, 1000000000L)));
  }
  const int hop = p.effective_hop();
  if (hop % p.check_every != 0) {
    // The boundary grid must contain every window boundary: check_every has to divide hop.
    p.check_every = grid_from_rate ? divisor_near(hop, p.check_every, kRateProbeSamples)
                                   : std::gcd(std::max(1, p.check_every), hop);
  }
  // From the rate only when the window is a duration (a window in samples is paper fidelity).
  if (p.fit_stride == 0)
    p.fit_stride = given.window == 0 && rate_hz > 0.0 && p.max_fit_rate_hz > 0.0
                       ? static_cast<int>(std::clamp(std::floor(rate_hz / p.max_fit_rate_hz), 1.0, 1000.0))
                       : 1;
  return p;
}

namespace {
// R per row over fit_stride: each row of a strided span stands for fit_stride samples (at stride 1,
// exactly the paper's R).
EkfConfig ekf_config(const FitterParams& p) {
  return {p.axial_weight, p.order, p.ekf_q, p.ekf_r / std::max(1, p.fit_stride), p.ekf_p0};
}
bool finite(const JointParams& p) {
  return p.j_t.allFinite() && p.j_s.allFinite() && p.o_t.allFinite() && p.o_s.allFinite();
}
}  // namespace

ParameterFitter::ParameterFitter(const FitterParams& params, const JointZero& zero)
    : given_(params), p_(params), zero_(zero), state_(1) {
  if (!zero_.at.enabled) state_.standing = StillSpanDetector(zero_.standing);
  // Warm start: the seed is the estimate in use from the first boundary on, as if fitted with
  // RMS e_j = cost_j, so the slip check (and the regular refits) judge it like any fit.
  if (p_.warm_start.enabled) {
    state_.has_params = true;
    state_.current = p_.warm_start.params;
    state_.version = 1;
    state_.last_status = FitStatus::Fitted;
    state_.baseline_cost_j = p_.warm_start.cost_j;
  }
  // All counts given in samples: nothing to wait for (the rate does not matter).
  if (auto g = BoundaryGrid::once_known(given_, std::nullopt)) install_grid(*g);
}

// Fills in the sample counts and sizes the window ring. Samples derived before the rate was
// known are replayed; no boundary can fall among them (validate: blocks >= kRateProbeSamples).
void ParameterFitter::install_grid(const BoundaryGrid& g) {
  p_ = resolved_for_rate(given_, g.rate_hz());
  grid_ = g;
  // Two windows: a slip found by a window's refit is looked for in the window before it too
  // (slip_in_window), where the window that held the slip motion may have been refused.
  state_.window = SampleWindow(static_cast<std::size_t>(2 * g.window() + 4 * g.check_every() + 16));
  std::vector<DerivedSample> early;
  early.swap(state_.before_rate);
  for (const DerivedSample& d : early) on_sample(d);
}

std::optional<ParamsUpdate> ParameterFitter::push(const ImuPairSample& sample) {
  ++state_.pushed;
  const std::optional<DerivedSample> d = state_.delay.push(sample);
  if (!grid_) {
    state_.rate.push(sample.t);
    if (state_.rate.ready()) install_grid(BoundaryGrid::for_rate(given_, state_.rate.rate_hz()));
  }
  if (!d) return std::nullopt;
  if (!grid_) {
    state_.before_rate.push_back(*d);
    return std::nullopt;
  }
  return on_sample(*d);
}

std::vector<ParamsUpdate> ParameterFitter::finish() {
  std::vector<ParamsUpdate> out;
  if (!grid_) {  // a stream shorter than the probe
    state_.rate.finish();
    install_grid(BoundaryGrid::for_rate(given_, state_.rate.rate_hz()));
  }
  for (const DerivedSample& d : state_.delay.finish())
    if (auto u = on_sample(d)) out.push_back(*u);
  return out;
}

std::optional<ParamsUpdate> ParameterFitter::on_sample(const DerivedSample& d) {
  state_.window.append(d);
  if (zero_.at.enabled && d.pair.t >= zero_.at.t0 && d.pair.t <= zero_.at.t1 && state_.zero_samples.size() < 20000)
    state_.zero_samples.push_back(d);
  // The standing pose stands in for the neutral pose of the flexion sign (the same span the fusion
  // calibrates on: both detect it on the same samples).
  if (state_.standing.push(d)) state_.zero_samples = state_.standing.samples();
  if (!grid_->is_boundary(d.index)) return std::nullopt;
  return process_boundary(d.index);
}

ParameterFitter::Span ParameterFitter::span(std::uint64_t first, std::uint64_t last, int stride,
                                            double half_width_s) const {
  Span out;
  first = std::max(first, state_.window.first_available());
  if (last < first) return out;
  // Every sample is smoothed (the means need the neighbours); the rows are taken afterwards.
  out.smoothed_copy.reserve(last - first + 1);
  for (std::uint64_t k = first; k <= last; ++k) out.smoothed_copy.push_back(state_.window.at(k));
  smooth_samples(out.smoothed_copy, half_width_s < 0.0 ? p_.axis_smoothing_s : half_width_s);
  const std::size_t n = out.smoothed_copy.size(), step = static_cast<std::size_t>(std::max(1, stride));
  const std::size_t rows = (n + step - 1) / step, i0 = (n - 1) % step;  // the last sample is a row
  out.smoothed.reserve(rows);
  out.raw.reserve(rows);
  for (std::size_t i = i0; i < n; i += step) {
    out.smoothed.push_back(&out.smoothed_copy[i]);
    out.raw.push_back(&state_.window.at(first + i));
  }
  return out;
}

double ParameterFitter::zero_interval_mean(const JointParams& p) const {
  if (state_.zero_samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  SampleSpan w;
  for (const DerivedSample& d : state_.zero_samples) w.push_back(&d);
  const AngleSeries a = angle_series(w, p, PlaneBasis::initial(p.j_t), PlaneBasis::initial(p.j_s));
  return std::accumulate(a.acc.begin(), a.acc.end(), 0.0) / static_cast<double>(a.acc.size());
}

// The update every boundary gets before any fit: where it falls on the grid, and the estimate in use.
ParamsUpdate ParameterFitter::boundary_update(std::uint64_t b, bool is_window) const {
  ParamsUpdate u;
  u.boundary_index = (b + 1) / static_cast<std::uint64_t>(p_.check_every) - 1;
  u.boundary_sample = b;
  u.window_index = state_.window_count > 0 ? state_.window_count - 1 : 0;
  u.kind = is_window ? BoundaryKind::Window : BoundaryKind::Check;
  show_estimate_in_use(u);
  return u;
}

void ParameterFitter::show_estimate_in_use(ParamsUpdate& u) const {
  u.has_params = state_.has_params;
  u.params = state_.current;
  u.version = state_.version;
  u.status = state_.last_status;
}

// One boundary. The steps run in order of precedence, and the first that produces new
// parameters answers the boundary: (1) a pending slip refit, (2) the growing refits after one,
// (3) the fast start, (4) on the hop grid, the scheduled window. A check boundary where none of
// them fits repeats the estimate in use.
ParamsUpdate ParameterFitter::process_boundary(std::uint64_t b) {
  const bool is_window = (b + 1) % static_cast<std::uint64_t>(p_.effective_hop()) == 0;
  if (is_window) ++state_.window_count;
  ParamsUpdate u = boundary_update(b, is_window);

  if (state_.has_params && p_.slip_detection) monitor_slip(b);
  if (state_.slip.start >= 0)
    if (auto refit = refit_after_slip(b, u)) return *refit;
  if (!is_window && state_.slip.start < 0)
    if (auto refit = grow_post_slip_refit(b, u)) return *refit;
  if (!is_window && state_.slip.start < 0 && p_.fast_start_s > 0.0)
    if (auto fs = fast_start(b, u)) return *fs;
  if (!is_window) return u;
  return scheduled_window(b, std::move(u));
}

// Step 1. A detected slip: a refit on the post-slip data once there are slip.min_refit samples
// of it, retried at every boundary. It is kept only if it explains those data much better than
// the parameters in use; otherwise it was no slip and the estimate in use is put back. A whole
// window without a usable refit abandons the detection. Refreshes `u` when the state changed.
std::optional<ParamsUpdate> ParameterFitter::refit_after_slip(std::uint64_t b, ParamsUpdate& u) {
  const std::uint64_t first = static_cast<std::uint64_t>(state_.slip.fit_first);
  const std::uint64_t len = b >= first ? b - first + 1 : 0;
  if (len < state_.slip.min_refit) return std::nullopt;
  const Span post_slip = span(first, b);
  const double old_rms = axis_rms(post_slip.smoothed, state_.current.j_t, state_.current.j_s);
  const EstimateInUse before{state_.current, state_.version, state_.baseline_cost_j};
  ParamsUpdate trial = u;
  if (fit_range(first, b, FitMode::Slip, trial)) {
    if (trial.cost_j < 0.5 * old_rms || (state_.slip.found_by_refit && smoothed_rms_below(first, b, state_.current, before.params, 0.5))) {
      trial.status = FitStatus::SlipRefit;
      trial.slip_sample = slip_change_point(before.params, state_.current, b);
      state_.slip.change_point = trial.slip_sample;
      state_.last_status = FitStatus::SlipRefit;
      state_.slip.post_slip_first = state_.slip.fit_first;
      state_.slip.last_refit_len = len;
      end_slip_detection();
      return trial;
    }
    state_.current = before.params;  // not better than the old parameters: it was no slip
    state_.version = before.version;
    state_.baseline_cost_j = before.baseline_cost_j;
    end_slip_detection();
  } else if (len >= static_cast<std::uint64_t>(p_.window)) {
    end_slip_detection();  // never found usable post-slip data: give up on this detection
  }
  show_estimate_in_use(u);
  return std::nullopt;
}

void ParameterFitter::end_slip_detection() {
  state_.slip.start = -1;
  state_.slip.elevated_run = 0;
  state_.slip.found_by_refit = false;
}

// RMS e_j of [first, last], on signals smoothed over refit_smoothing_s, is below `fraction` x that
// of `than`'s axes for `axes`' axes. Both readings under wobble use it: the raw e_j has a floor
// there that no axis removes, while the axis error is in the gait band. False when off (0).
bool ParameterFitter::smoothed_rms_below(std::uint64_t first, std::uint64_t last, const JointParams& axes,
                                         const JointParams& than, double fraction) const {
  if (!(p_.refit_smoothing_s > 0.0)) return false;
  const Span sw = span(first, last, 1, p_.refit_smoothing_s);
  const SampleSpan& w = sw.smoothed;
  if (w.empty()) return false;
  return axis_rms(w, axes.j_t, axes.j_s) < fraction * axis_rms(w, than.j_t, than.j_s);
}

// Step 2. After a slip refit, regular refits on the growing post-slip data, each on at least
// twice the samples of the last, until the post-slip data fill a window (the scheduled windows
// then take over).
std::optional<ParamsUpdate> ParameterFitter::grow_post_slip_refit(std::uint64_t b, const ParamsUpdate& u) {
  if (state_.slip.post_slip_first < 0 || state_.slip.last_refit_len == 0) return std::nullopt;
  const std::uint64_t first = static_cast<std::uint64_t>(state_.slip.post_slip_first);
  const std::uint64_t len = b - first + 1;
  if (len >= static_cast<std::uint64_t>(p_.window)) {
    state_.slip.last_refit_len = 0;
    return std::nullopt;
  }
  if (len < 2 * state_.slip.last_refit_len) return std::nullopt;
  ParamsUpdate trial = u;
  if (!fit_range(first, b, FitMode::Regular, trial)) return std::nullopt;
  trial.status = FitStatus::SlipRefit;
  // Same slip: the fusion turns its pre-slip basis again with these better parameters and
  // re-anchors over the longer post-slip span (AngleFusion::adopt).
  trial.slip_sample = state_.slip.change_point;
  state_.last_status = FitStatus::SlipRefit;
  state_.slip.last_refit_len = len;
  return trial;
}

// Step 4. The scheduled window: the last `window` samples, never reaching back before a slip.
// Held while a detected slip waits for its post-slip data.
ParamsUpdate ParameterFitter::scheduled_window(std::uint64_t b, ParamsUpdate u) {
  const std::uint64_t window = static_cast<std::uint64_t>(p_.window);
  std::uint64_t first = b + 1 >= window ? b + 1 - window : 0;
  if (state_.slip.post_slip_first >= 0) first = std::max(first, static_cast<std::uint64_t>(state_.slip.post_slip_first));
  u.status = state_.has_params ? FitStatus::Held : FitStatus::Initialising;  // unless the fit says so
  if (state_.slip.start >= 0) {
    u.note = "slip suspected: waiting for post-slip data";
    state_.last_status = u.status;
    return u;
  }
  const FitMode mode = state_.has_params ? FitMode::Regular : FitMode::First;
  const EstimateSnapshot before = snapshot();
  const bool fitted = fit_range(first, b, mode, u);
  state_.last_status = u.status;
  if (mode == FitMode::First && fitted) state_.settle_until = static_cast<std::int64_t>(b + window);
  if (mode == FitMode::Regular && fitted)
    if (auto slip = slip_in_window(b, first, before, u)) return *slip;
  return u;
}

ParameterFitter::EstimateSnapshot ParameterFitter::snapshot() const {
  return {{state_.current, state_.version, state_.baseline_cost_j}, state_.cov_j, state_.cov_o};
}

void ParameterFitter::restore(const EstimateSnapshot& s) {
  state_.current = s.in_use.params;
  state_.version = s.in_use.version;
  state_.baseline_cost_j = s.in_use.baseline_cost_j;
  state_.cov_j = s.cov_j;
  state_.cov_o = s.cov_o;
}

namespace {
double axis_turn_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) * 180.0 / M_PI;
}
}  // namespace

// Step 4b. A scheduled refit that turned an axis by more than slip_axis_jump_deg: a slip the block
// check missed (soft-tissue wobble). The refit is set aside, and the slip is armed at the slip
// motion in the window (slip_motion): the slip refit (step 1) then fits the data after it and the
// fusion re-anchors from the output before it, as for a slip the block check found. Without a
// slip motion, or when the slip refit does not explain the post-slip data better, the window's
// refit stands as it was. `regular`: the window's update with the refit. Measured in
// docs/ACCURACY.md ("Slips under wobble found by the window's refit").
std::optional<ParamsUpdate> ParameterFitter::slip_in_window(std::uint64_t b, std::uint64_t first,
                                                            const EstimateSnapshot& before,
                                                            const ParamsUpdate& regular) {
  if (!p_.slip_detection || !(p_.slip_axis_jump_deg > 0.0) || state_.slip.start >= 0) return std::nullopt;
  const JointParams& old_p = before.in_use.params;
  const double turn = std::max(axis_turn_deg(old_p.j_t, state_.current.j_t), axis_turn_deg(old_p.j_s, state_.current.j_s));
  if (!(turn > p_.slip_axis_jump_deg)) return std::nullopt;
  const EstimateSnapshot refit = snapshot();
  // The slip may lie in the window before (its refit refused: "residual too large for a hinge"
  // when it held both the pre-slip data and the slip motion, exo gait seed 22), so look back one
  // more window, no further than the last slip.
  const std::uint64_t back = static_cast<std::uint64_t>(p_.window);
  std::uint64_t lo = std::max<std::uint64_t>(state_.window.first_available(), first >= back ? first - back : 0);
  if (state_.slip.post_slip_first >= 0) lo = std::max(lo, static_cast<std::uint64_t>(state_.slip.post_slip_first));
  const SlipMotion m = slip_motion(lo, b, old_p, refit.in_use.params);
  if (!m.found) return std::nullopt;  // no slip motion in the window: a large regular refit, not a slip
  restore(before);
  arm_slip(static_cast<std::int64_t>(m.first), b);
  state_.slip.fit_first = std::max<std::int64_t>(state_.slip.fit_first, static_cast<std::int64_t>(m.last) + 1);
  state_.slip.found_by_refit = true;
  ParamsUpdate u = regular;
  show_estimate_in_use(u);
  if (auto slip = refit_after_slip(b, u)) return slip;
  if (state_.slip.start >= 0 && b + 1 < static_cast<std::uint64_t>(state_.slip.fit_first) + state_.slip.min_refit) {
    // Too little data after the slip yet: the slip refit is retried at the next boundaries.
    u.status = FitStatus::Held;
    u.note = "slip found by the window's refit (an axis turned by " + std::to_string(static_cast<int>(turn)) +
             " deg): waiting for post-slip data";
    state_.last_status = u.status;
    return u;
  }
  end_slip_detection();
  restore(refit);  // no slip refit explained the data better: the window's refit stands
  return std::nullopt;
}

// The slip motion in [lo, b]: the peak of e(k) = min(|e_j| with the old axes, |e_j| with the
// window's refit), e_j of the signals smoothed over refit_smoothing_s, and the samples around it
// above half the peak. The sensor turning on the limb is hinge motion for no axes, while the data
// before it fit the old axes and the data after it the refit's (the minimum keeps the post-slip
// data low: with the old axes alone they were 2.8-8x the fit's e_j and hid the peak). found: the
// peak is at least slip_ratio x the median of e (1 deg wobble, 200 Hz, seeds 21/22/31/44: peaks
// 0.96-1.94 rad/s, 4.2-23x the median; a slow slip has no such peak and is left to the refits).
ParameterFitter::SlipMotion ParameterFitter::slip_motion(std::uint64_t lo, std::uint64_t b, const JointParams& old_p,
                                                         const JointParams& refit) const {
  SlipMotion m;
  if (!(p_.refit_smoothing_s > 0.0)) return m;
  const Span sw = span(lo, b, 1, p_.refit_smoothing_s);
  const SampleSpan& w = sw.smoothed;
  if (w.size() < 3) return m;
  std::vector<double> e(w.size());
  for (std::size_t i = 0; i < w.size(); ++i)
    e[i] = std::min(std::abs(axis_residual(w[i]->sgyr_t, w[i]->sgyr_s, old_p.j_t, old_p.j_s)),
                    std::abs(axis_residual(w[i]->sgyr_t, w[i]->sgyr_s, refit.j_t, refit.j_s)));
  const std::size_t peak = static_cast<std::size_t>(std::max_element(e.begin(), e.end()) - e.begin());
  std::vector<double> sorted = e;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  if (!(e[peak] >= p_.slip_ratio * sorted[sorted.size() / 2])) return m;
  std::size_t i0 = peak, i1 = peak;
  while (i0 > 0 && e[i0 - 1] > 0.5 * e[peak]) --i0;
  while (i1 + 1 < e.size() && e[i1 + 1] > 0.5 * e[peak]) ++i1;
  m.found = true;
  m.first = w[i0]->index;
  m.last = w[i1]->index;
  return m;
}

// Marks a slip from sample `start`: the refit skips the slip motion (slip_settle_s, at least one
// check block) and waits for slip_min_refit(_s) of post-slip data. Both in seconds measured on
// the samples from `start` to b.
void ParameterFitter::arm_slip(std::int64_t start, std::uint64_t b) {
  const std::uint64_t ce = static_cast<std::uint64_t>(p_.check_every);
  state_.slip.start = start;
  const std::uint64_t e0 = static_cast<std::uint64_t>(start);
  const double dt =
      b > e0 ? (state_.window.at(b).pair.t - state_.window.at(e0).pair.t) / static_cast<double>(b - e0) : 0.0;
  std::int64_t skip = static_cast<std::int64_t>(ce);
  if (dt > 0.0) skip = std::max(skip, static_cast<std::int64_t>(std::lround(p_.slip_settle_s / dt)));
  state_.slip.fit_first = start + skip;
  state_.slip.min_refit = static_cast<std::uint64_t>(p_.slip_min_refit);
  if (p_.slip_min_refit == 0)
    state_.slip.min_refit = dt > 0.0 ? static_cast<std::uint64_t>(std::max(1L, std::lround(p_.slip_min_refit_s / dt)))
                                 : static_cast<std::uint64_t>(p_.window / 3);
}

// Step 3 of a boundary. Before the first parameters: a first fit on the last (at most
// `window`) samples once fast_start_s of them exist and both sensors move, kept only if
// informative enough for its length. After any first fit, for one window: a regular refit on the last (at most `window`)
// samples at every check boundary (carried covariance, improvement test), so the parameters of
// a short first span are replaced as soon as more motion says better, instead of lasting a whole
// window (the transient after the first fit).
std::optional<ParamsUpdate> ParameterFitter::fast_start(std::uint64_t b, const ParamsUpdate& u) {
  const std::uint64_t window = static_cast<std::uint64_t>(p_.window);
  const std::uint64_t n = b + 1;
  const std::uint64_t first = n >= window ? n - window : 0;
  if (!state_.has_params) {
    const double dt = b > state_.window.first_available()
                          ? (state_.window.at(b).pair.t - state_.window.at(state_.window.first_available()).pair.t) /
                                static_cast<double>(b - state_.window.first_available())
                          : 0.0;
    if (!(dt > 0.0) || static_cast<double>(n) * dt < p_.fast_start_s) return std::nullopt;
    // Cheap motion test on the last fast_start_s before the multi-start.
    const std::uint64_t recent = std::min<std::uint64_t>(n, static_cast<std::uint64_t>(std::lround(p_.fast_start_s / dt)));
    if (!both_sensors_move(span(b + 1 - recent, b).smoothed)) return std::nullopt;
    ParamsUpdate trial = u;
    if (!fit_range(first, b, FitMode::First, trial, p_.fast_start_min_info)) return std::nullopt;
    state_.last_status = trial.status;
    state_.settle_until = static_cast<std::int64_t>(b + window);
    return trial;
  }
  if (static_cast<std::int64_t>(b) > state_.settle_until) return std::nullopt;
  ParamsUpdate trial = u;
  if (fit_range(first, b, FitMode::Regular, trial)) {
    state_.last_status = trial.status;
    return trial;
  }
  return std::nullopt;
}

// The sample from which the new parameters explain the data better than the old ones: the
// change point minimising sum_{k<m} e_old(k)^2 + sum_{k>=m} e_new(k)^2 around the detection.
// During the slip motion itself the true axis moves from the old to the new one; switching at
// the middle of that motion makes the gyro-angle errors of the two halves cancel to first order.
std::int64_t ParameterFitter::slip_change_point(const JointParams& old_p, const JointParams& new_p,
                                                std::uint64_t b) const {
  const std::uint64_t ce = static_cast<std::uint64_t>(p_.check_every);
  const std::uint64_t lo0 =
      static_cast<std::uint64_t>(std::max<std::int64_t>(0, state_.slip.start - static_cast<std::int64_t>(2 * ce)));
  const std::uint64_t hi = std::min<std::uint64_t>(b, static_cast<std::uint64_t>(state_.slip.fit_first) + 2 * ce);
  const Span sw = span(lo0, hi);
  const SampleSpan& w = sw.smoothed;
  if (w.size() < 2) return state_.slip.start;
  std::vector<double> old_c(w.size() + 1, 0.0), new_c(w.size() + 1, 0.0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double eo = axis_residual(w[i]->sgyr_t, w[i]->sgyr_s, old_p.j_t, old_p.j_s);
    const double en = axis_residual(w[i]->sgyr_t, w[i]->sgyr_s, new_p.j_t, new_p.j_s);
    old_c[i + 1] = old_c[i] + eo * eo;
    new_c[i + 1] = new_c[i] + en * en;
  }
  std::size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t m = 1; m < w.size(); ++m) {
    const double c = old_c[m] + (new_c[w.size()] - new_c[m]);
    if (c < best_cost) {
      best_cost = c;
      best = m;
    }
  }
  return static_cast<std::int64_t>(w[best]->index);
}

void ParameterFitter::monitor_slip(std::uint64_t b) {
  const std::uint64_t ce = static_cast<std::uint64_t>(p_.check_every);
  const std::uint64_t first = b + 1 - ce;
  const Span sw = span(first, b);
  const SampleSpan& w = sw.smoothed;
  if (!both_sensors_move(w)) return;  // too little motion to tell either way
  const double rms = axis_rms(w, state_.current.j_t, state_.current.j_s);
  const bool elevated = rms > std::max(p_.slip_ratio * state_.baseline_cost_j, p_.slip_floor);
  if (!elevated) {
    state_.slip.elevated_run = 0;
    return;
  }
  if (state_.slip.elevated_run == 0) state_.slip.elevated_first = static_cast<std::int64_t>(first);
  ++state_.slip.elevated_run;
  if (state_.slip.elevated_run >= p_.slip_blocks && state_.slip.start < 0) arm_slip(state_.slip.elevated_first, b);
}

namespace {
// A refused fit: why, for the update's note (the estimate in use is unchanged).
bool refuse(ParamsUpdate& u, const char* why) {
  u.note = why;
  return false;
}
bool finite_axes(const AxisFit& af) { return af.j_t.allFinite() && af.j_s.allFinite(); }
}  // namespace

// The steps of one fit of [first, last]: the span and its motion, the axes, their signs (first
// fit and slip refit), the information they carry, the positions, and the new estimate. A step
// that refuses says why in u.note and leaves the estimate in use as it was.
bool ParameterFitter::fit_range(std::uint64_t first, std::uint64_t last, FitMode mode, ParamsUpdate& u,
                                double min_info) {
  if (min_info < 0.0) min_info = p_.min_axis_info;
  const Span sw = span(first, last, p_.fit_stride);
  const SampleSpan& w = sw.smoothed;
  if (w.empty()) return refuse(u, "no samples");
  describe_span(sw, u);
  if (!both_sensors_move(w)) return refuse(u, "low excitation: a sensor is nearly still");

  AxisFit af = fit_axes_for(mode, w);
  u.axis_info = af.min_info;
  if (!finite_axes(af)) return refuse(u, "axis fit diverged");
  if (residual_too_large(af)) return refuse(u, "axis fit rejected: residual too large for a hinge");
  // A refit the raw test confirms may still be taken for its axes alone (refit_smoothing_s).
  bool axes_only = false;
  if (mode == FitMode::Regular && confirms_estimate_in_use(af, u)) {
    if (!smoothed_cost_improves(first, last, af)) return false;
    axes_only = true;
  }

  const Offsets o0 = offsets_in_use();
  JointParams np = mode == FitMode::Regular ? continued_axes(af) : axes_with_signs(w, mode, o0, af, u);
  // Regular windows start from the carried covariance, which holds what earlier windows said about
  // the weak directions; the improvement test above keeps them from wandering. The first fit and
  // slip refits have no such prior and must be informative on their own.
  if (mode != FitMode::Regular && af.min_info < min_info)
    return refuse(u, "low excitation: axis not observable (motion about one axis only)");

  const PositionFit pf = fit_positions_for(sw.raw, mode, o0, np);
  u.cost_o = pf.rms;
  const bool o_fitted = !axes_only && usable_positions(pf);
  if (o_fitted) {
    np.o_t = pf.o_t;
    np.o_s = pf.o_s;
  } else {
    np.o_t = o0.o_t;
    np.o_s = o0.o_s;
    shift_along_axis(np.o_t, np.o_s, np.j_t, np.j_s);
    u.note = axes_only ? "axes refitted on the smoothed e_j (the raw e_j improved by less than min_rel_improvement); positions held"
                       : "positions held (not observable in this window)";
  }
  if (!finite(np)) return refuse(u, "fit produced non-finite parameters");
  install(np, af, mode, o_fitted ? &pf.cov : nullptr, u);
  return true;
}

// Where the fitted span lies, and how well the estimate in use explains it (cost_j, rad/s).
void ParameterFitter::describe_span(const Span& sw, ParamsUpdate& u) const {
  u.fit_first_sample = sw.smoothed_copy.front().index;
  u.fit_last_sample = sw.smoothed_copy.back().index;
  u.t_begin = sw.smoothed_copy.front().pair.t;
  u.t_end = sw.smoothed_copy.back().pair.t;
  if (state_.has_params) u.cost_j = axis_rms(sw.smoothed, state_.current.j_t, state_.current.j_s);
}

// Both sensors turn by at least min_gyro_rms (RMS |g|): a still sensor says nothing about its axis.
bool ParameterFitter::both_sensors_move(const SampleSpan& w) const {
  double rt = 0.0, rs = 0.0;
  gyro_rms(w, &rt, &rs);
  return !(std::min(rt, rs) < p_.min_gyro_rms);
}

// The residual is too large for a hinge: RMS e_j above max_rel_cost_j x RMS |g|.
bool ParameterFitter::residual_too_large(const AxisFit& af) const {
  return af.rms > p_.max_rel_cost_j * af.rms_gyro;
}

// The axis fit of each mode: the first fit is a multi-start over the sphere; a regular window
// starts from the axes in use, their covariance and offsets (axial rows). A slip refit runs both
// the fit from the axes in use and the multi-start, and keeps the lower e_j: after a large slip
// the pre-slip axes lie in another basin of e_j. Measured on slow, nearly planar exoskeleton
// gait (seed 41, thigh -50 deg, 0.75 s of post-slip data): the fit from the pre-slip axes stopped
// 6 deg from the new axis at RMS e_j 0.0073 rad/s, the multi-start 0.7 deg from it at 0.0031; the
// later refits, which start from the axes in use, stayed in that basin for 15 s (zero +1.19 deg).
AxisFit ParameterFitter::fit_axes_for(FitMode mode, const SampleSpan& w) const {
  const EkfConfig c = ekf_config(p_);
  if (mode == FitMode::First) return fit_axes_multistart(w, p_.multistart_grid, c);
  const bool regular = mode == FitMode::Regular;
  const AxisFit af = fit_axes(w, state_.current.j_t, state_.current.j_s, c,
                              p_.carry_covariance && regular ? &state_.cov_j : nullptr,
                              regular ? &state_.current.o_t : nullptr, regular ? &state_.current.o_s : nullptr);
  if (mode != FitMode::Slip) return af;
  const AxisFit global = fit_axes_multistart(w, p_.multistart_grid, c);
  return global.rms < af.rms ? global : af;
}

// A regular refit that lowers RMS e_j by less than min_rel_improvement: the parameters in use
// explain this window about as well as its own minimiser, so they are kept (and said to fit).
bool ParameterFitter::confirms_estimate_in_use(const AxisFit& af, ParamsUpdate& u) const {
  if (!(p_.min_rel_improvement > 0.0 && af.rms > (1.0 - p_.min_rel_improvement) * u.cost_j)) return false;
  u.status = FitStatus::Fitted;
  u.note = "confirmed: refit would lower RMS e_j by only " +
           std::to_string(static_cast<int>(100.0 * (1.0 - af.rms / std::max(u.cost_j, 1e-12)))) + "%";
  return true;
}

// The second reading of the improvement test: the refit's axes lower the RMS e_j of the span,
// smoothed over refit_smoothing_s, by at least min_rel_improvement (FitterParams).
bool ParameterFitter::smoothed_cost_improves(std::uint64_t first, std::uint64_t last, const AxisFit& af) const {
  if (!(p_.min_rel_improvement > 0.0)) return false;
  return smoothed_rms_below(first, last, continued_axes(af), state_.current, 1.0 - p_.min_rel_improvement);
}

ParameterFitter::Offsets ParameterFitter::offsets_in_use() const {
  if (!state_.has_params) return {Vec3::Zero(), Vec3::Zero()};
  return {state_.current.o_t, state_.current.o_s};
}

// A regular window's axes: e_j cannot tell j from -j, so each stays on the side of the one in use.
JointParams ParameterFitter::continued_axes(const AxisFit& af) const {
  JointParams np;
  np.j_t = af.j_t;
  np.j_s = af.j_s;
  if (np.j_t.dot(state_.current.j_t) < 0.0) np.j_t = -np.j_t;
  if (np.j_s.dot(state_.current.j_s) < 0.0) np.j_s = -np.j_s;
  return np;
}

// First fit and slip refit: the signs e_j leaves open. The relative sign comes from the data
// (it needs positions for the joint-centre accelerations, hence a preliminary position fit), the
// global one from global_axis_sign. With the signs settled, the accelerometer axial rows refine
// the axes as in regular windows; `af` and u.axis_info then describe the refined fit.
JointParams ParameterFitter::axes_with_signs(const SampleSpan& w, FitMode mode, const Offsets& o0, AxisFit& af,
                                             ParamsUpdate& u) const {
  const EkfConfig c = ekf_config(p_);
  JointParams np;
  np.j_t = af.j_t;
  np.j_s = af.j_s;
  const PositionFit prelim = fit_positions(w, o0.o_t, o0.o_s, np.j_t, np.j_s, c);
  np.o_t = prelim.o_t;
  np.o_s = prelim.o_s;
  if (resolve_relative_sign(w, np).sign < 0) np.j_s = -np.j_s;
  const int global = global_axis_sign(w, mode, np);
  np.j_t *= global;
  np.j_s *= global;
  if (p_.axial_weight > 0.0) {
    const AxisFit refined = fit_axes(w, np.j_t, np.j_s, c, nullptr, &np.o_t, &np.o_s);
    if (finite_axes(refined) && refined.rms <= p_.max_rel_cost_j * refined.rms_gyro) {
      af = refined;
      np.j_t = af.j_t.dot(np.j_t) >= 0.0 ? af.j_t : Vec3(-af.j_t);
      np.j_s = af.j_s.dot(np.j_s) >= 0.0 ? af.j_s : Vec3(-af.j_s);
      u.axis_info = af.min_info;
    }
  }
  return np;
}

// +1 or -1 for both axes: a slip refit keeps the side of the axes in use (the angle's sign must
// not flip at a slip); a first fit takes the flexion convention, from the neutral pose when it is
// automatic (flexion_sign 0) or as configured.
int ParameterFitter::global_axis_sign(const SampleSpan& w, FitMode mode, const JointParams& np) const {
  if (mode == FitMode::Slip) return np.j_t.dot(state_.current.j_t) + np.j_s.dot(state_.current.j_s) >= 0.0 ? +1 : -1;
  if (p_.flexion_sign == 0) return flexion_sign_heuristic(w, np, zero_interval_mean(np));
  return canonical_axis_sign(np.j_t) * p_.flexion_sign;
}

// The positions for the settled axes, on the samples as received (o feeds the fusion's raw data),
// from the offsets in use; a regular window also from their carried covariance.
PositionFit ParameterFitter::fit_positions_for(const SampleSpan& raw, FitMode mode, const Offsets& o0,
                                               const JointParams& np) const {
  const bool carry_o = p_.carry_covariance && mode == FitMode::Regular;
  return fit_positions(raw, o0.o_t, o0.o_s, np.j_t, np.j_s, ekf_config(p_), carry_o ? &state_.cov_o : nullptr);
}

// Fitted positions are kept when finite, observable (min_pos_info) and within max_offset.
bool ParameterFitter::usable_positions(const PositionFit& pf) const {
  return pf.o_t.allFinite() && pf.o_s.allFinite() && pf.min_info >= p_.min_pos_info &&
         pf.o_t.norm() <= p_.max_offset && pf.o_s.norm() <= p_.max_offset;
}

// The accepted fit becomes the estimate in use. fitted_cov_o: the position fit's posterior when
// the positions were fitted, null when they were held.
void ParameterFitter::install(const JointParams& np, const AxisFit& af, FitMode mode,
                              const Eigen::Matrix<double, 6, 6>* fitted_cov_o, ParamsUpdate& u) {
  state_.current = np;
  // Sign flips of the axes change the spherical angles; a fresh start of the covariance is the
  // honest choice after the first fit and after a slip.
  state_.cov_j = mode == FitMode::Regular ? af.cov : Eigen::Matrix4d(p_.ekf_p0 * Eigen::Matrix4d::Identity());
  if (fitted_cov_o)
    state_.cov_o = *fitted_cov_o;
  else if (mode != FitMode::Regular)
    state_.cov_o = p_.ekf_p0 * Eigen::Matrix<double, 6, 6>::Identity();
  state_.has_params = true;
  ++state_.version;
  state_.baseline_cost_j = af.rms;
  u.has_params = true;
  u.params = np;
  u.version = state_.version;
  u.cost_j = af.rms;
  u.status = FitStatus::Fitted;
}

const char* fit_status_name(int code, const char* none) {
  return code >= 0 && code <= static_cast<int>(FitStatus::SlipRefit) ? to_string(static_cast<FitStatus>(code)) : none;
}

const char* to_string(FitStatus status) {
  switch (status) {
    case FitStatus::Initialising: return "initialising";
    case FitStatus::Fitted: return "fitted";
    case FitStatus::Held: return "held";
    case FitStatus::SlipRefit: return "slip_refit";
  }
  return "unknown";
}

}  // namespace jointflow
