#pragma once
// ParameterFitter: the windowed online fit of the joint axis j and joint position o
// (paper Algorithm 3, eq. 8, with the fixes of docs/METHOD.md).
//
// Feed paired samples one at a time with push(). The fitter works on a grid of boundaries, one
// every `check_every` samples; every `hop`-th sample is also a scheduled window boundary. Because
// the gyro derivative needs two future samples, the update for the boundary that ends at sample b
// is returned by the push() of sample b+2 (or by finish()). Exactly one ParamsUpdate is returned
// per boundary.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "jointflow/boundary_grid.hpp"
#include "jointflow/fitter_state.hpp"
#include "jointflow/param_range.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/sample_rate.hpp"
#include "jointflow/sample_window.hpp"
#include "jointflow/types.hpp"
#include "jointflow/window_fit.hpp"
#include "jointflow/warm_start.hpp"
#include "jointflow/zero_calibration.hpp"
#include "jointflow/status.hpp"

namespace jointflow {

struct FitterParams {
  // --- Paper parameters (Algorithm 2/3) ---
  // s_w, samples per window (paper: 500). 0 = `window_s` at the data's rate (sample_rate.hpp),
  // rounded to whole check blocks: the paper's 500 samples are 5 s at its 100 Hz, and at 1 kHz
  // 500 samples are 0.5 s, less than a stride (measured: 23.9 deg RMSE and 100 false slip refits
  // on simulated gait, 0.65 deg with 5000). Give it in samples for paper fidelity.
  int window = 0;
  double window_s = 5.0;    // s, the window when `window` is 0
  int order = 6;            // EKF iterations per window (paper: 6)
  int hop = 0;              // samples between scheduled fits; 0 = window (paper)
  double ekf_q = 1e-3;      // Q = q I, process noise per iteration (paper: 1e-3)
  double ekf_r = 1e-3;      // R = r I_N, pseudo-measurement noise (paper: 1e-3)
  double ekf_p0 = 1.0;      // P0 = p0 I (paper: 1)

  // --- Robustness (not in the paper; see docs/METHOD.md and the README) ---
  // Start each window's filter from the previous window's posterior covariance instead of P0.
  // The paper resets to P0 = I; then a window whose motion leaves a direction of j or o
  // unobservable lets that direction wander freely (seen on the OpenAXES robot data, where j_S
  // drifted by 70 deg over 40 s). Carrying the covariance keeps the information of earlier windows,
  // and Q (added each iteration) still lets the parameters follow slow changes.
  bool carry_covariance = true;
  // A refit replaces the parameters only if it lowers the window's RMS e_j by at least this
  // fraction against the parameters in use. Where the cost is flat (weak excitation, e.g. a robot
  // moving mostly about parallel axes) the minimiser otherwise wanders along the valley and moves
  // the angle's zero; where parameters really changed, the old ones fit much worse. 0 = always.
  double min_rel_improvement = 0.1;
  // s, half-width of the centred moving mean of the improvement test's second reading. Soft-tissue
  // wobble (3-15 Hz) sets a floor under RMS e_j that no axis removes (0.35-0.43 rad/s at 1 deg
  // RMS), so a regular refit then lowers the raw RMS by a few percent even where its axes are
  // better (1 deg wobble, 200 Hz: the thigh axis kept 3.7-11 deg off for 15 s after a slip, each
  // refit "confirmed" at 0-4 %). The axis error is in the gait band: a refit that lowers the RMS
  // e_j of the span smoothed over this half-width by min_rel_improvement is taken for its axes,
  // and its positions are held (o moves the accelerometer angle's mean; a position refit taken
  // this way moved the zero by 9 deg at 40 Hz). Measured in docs/ACCURACY.md ("Refits under
  // wobble"). 0 = off (the raw test alone).
  double refit_smoothing_s = 0.2;
  double axial_weight = 0.1;  // rad/s per m/s^2, see EkfConfig::axial_weight (0 = paper)
  // s, half-width of the centred moving mean applied to the signals of a fitted span (zero phase:
  // the fit runs at the window's end, the span is all in the past). Soft tissue puts most of its
  // angular velocity and acceleration above the gait band, and |g x j| of a noisy g is biased up;
  // with 1 deg RMS wobble the axis error fell from ~20 deg to ~4 deg. 0 = raw signals.
  double axis_smoothing_s = 0.04;
  // Rows of a fit (the EKF windows of Algorithm 2, axes and positions): every `fit_stride`-th
  // sample of the span, counted back from its last, each row counting fit_stride times (R /
  // fit_stride), so the window keeps the information of all its samples. 1 = every sample (the
  // paper, the default). 0 = floor(rate / max_fit_rate_hz), at least 1, when the window is a
  // duration (window 0; else 1). Slip checks and the slip's change point keep every sample.
  // A CPU option, off by default because it costs accuracy (docs/SERVICES-BENCH.md, "Fit
  // stride"): at 1 kHz, stride 5 (0 with 200 Hz) lowers the fitter's CPU by ~20 % in the
  // services benchmark and raises the gait RMSE from 0.195 to 0.208 deg (mean of seeds 1-10).
  int fit_stride = 1;
  double max_fit_rate_hz = 200.0;  // Hz, the rows per second a fit uses at most (fit_stride 0)
  // Samples between slip checks (the boundary grid); must divide hop. 0 = `check_s` at the data's
  // rate, at least kRateProbeSamples, adjusted to a divisor of hop (25 at 100 Hz, 250 at 1 kHz).
  int check_every = 0;
  double check_s = 0.25;         // s, the check block when `check_every` is 0
  double min_gyro_rms = 0.05;    // rad/s, each sensor, below which a window is "standing still"
  double min_axis_info = 1e-8;   // (rad/s)^2, smallest eigenvalue of H^T H / N for j: a first fit
                                 // or slip refit below it is not informative (next to no
                                 // excitation; NOT one-axis motion, see README "method" rule 9).
                                 // Measured: OpenAXES robot windows 7e-8..6e-5 (and fit well),
                                 // simulated gait 0.5..1.5, thigh-still knee swings ~0.5.
  double max_rel_cost_j = 0.35;  // accept a j fit only if RMS(e_j) / RMS(|g|) is below this
  double min_pos_info = 1e-3;    // smallest non-flat eigenvalue of H^T H / N for o, else o is held
  double max_offset = 1.0;       // m, |o_i| bound (paper: o in [-1, 1])
  int multistart_grid = 13;      // directions per sensor for the first fit's multi-start
  // Slip detection: a run of `slip_blocks` check blocks whose e_j RMS (with current parameters)
  // exceeds both slip_ratio x the fitted window's RMS and slip_floor.
  bool slip_detection = true;
  double slip_ratio = 4.0;
  double slip_floor = 0.15;      // rad/s
  int slip_blocks = 3;
  // deg. A scheduled window whose refit turns an axis by more than this is a slip the block check
  // missed: under soft-tissue wobble the blocks after a 50 deg slip are only 0.9-3.5x the fit's
  // e_j (the wobble's floor), so no run of slip_blocks passes slip_ratio, and the regular refit
  // 5 s later then took the new axes without re-anchoring (the zero moved by 2-10 deg). Such a
  // refit, when its window also holds a slip motion (a peak of e_j that no axes explain), is
  // handled as a slip detected there (a slip refit on the data after it; the fusion turns its
  // pre-slip basis and re-anchors). Measured
  // largest regular refit turns without a slip: rigid gait 0.2 deg (40 Hz-1 kHz), real
  // recordings 4.8 deg, 1 deg wobble 18.1 deg (exo gait, 200 Hz); docs/ACCURACY.md ("Slips under
  // wobble found by the window's refit"). 0 = off.
  double slip_axis_jump_deg = 25.0;
  // Samples of post-slip data (after slip_settle_s) before the first slip refit; 0 =
  // slip_min_refit_s at the data's rate. Formerly window/3 (1.7 s), which put the recovery at
  // 2.9 s after the slip; the refit is retried each check block until it is accepted.
  int slip_min_refit = 0;
  double slip_min_refit_s = 0.75;  // s
  // s, from the start of a detected slip, left out of the refit: the slip motion itself (the
  // simulator's slips take 0.2 s). At least one check block. In seconds, not samples, so that a
  // 200 Hz or 1 kHz stream skips the same motion (one 25-sample block is only 0.125 s at 200 Hz,
  // and the refit then saw the end of the slip, was rejected, and the slip was found 1 s late).
  double slip_settle_s = 0.25;
  // Fast start (not in the paper): before the first parameters, a first fit is tried at every
  // check boundary once `fast_start_s` of data exist, on the last window's worth of samples (at
  // most `window`), and kept when its axis information reaches `fast_start_min_info`. After any
  // first fit, for one window, the last window's samples are refitted at every check boundary
  // (improvement-gated), so the parameters of a short first span do not last a whole window.
  // The paper's first angle comes after one full window (5 s; 12.5 s at 40 Hz with 500 samples)
  // of motion. 0 = off (neither).
  double fast_start_s = 1.5;
  // (rad/s)^2, smallest eigenvalue of H^T H / N a first fit on less than a window needs (a full
  // window needs only min_axis_info). Simulated gait: 0.5-1.5; the OpenAXES robot windows
  // 7e-8..6e-5, which therefore wait for a full window as before.
  double fast_start_min_info = 0.05;
  int flexion_sign = 0;          // 0 = auto, +1 / -1 forces the sign convention
  WarmStart warm_start;          // seed parameters of an earlier run (warm_start.hpp); off by default

  // Valid once the sample counts are known (resolved_for_rate, or all given in samples).
  int effective_hop() const { return hop > 0 ? hop : window; }
};

// Checks a parameter set (every numeric field against fitter_param_ranges(), then the rules
// between fields); the CLIs and the config loader report its message.
Status validate(const FitterParams& p);
// The range of every numeric FitterParams field, by field name. The bounds keep one boundary's
// work and the buffers finite: at window 100000, order 100 and multistart_grid 64 one first fit
// takes 3 s of CPU, not hours (deploy/README.md, "Config ranges"), and every product
// of two fields stays far from int overflow.
const std::vector<ParamRange>& fitter_param_ranges();

// True when some sample count is a duration to be turned into samples at the data's rate.
bool needs_rate(const FitterParams& p);
// The parameters with every sample count filled in for data at rate_hz (window and check_every
// from window_s and check_s when 0; check_every made a divisor of the hop). Without needs_rate
// only the check grid is adjusted to divide the hop (as it always was). The fitter and the
// fusion service call this with the same rate from the same first samples, so they agree on the
// grid (sample_rate.hpp).
FitterParams resolved_for_rate(const FitterParams& p, double rate_hz);

// The window is in samples (the paper's 500 are 5 s at its 100 Hz). At other rates the same
// count covers another duration: at 1 kHz 0.5 s, less than a stride, and the fits then chase
// noise (measured: 17-31 deg RMSE and dozens of false slip refits on simulated gait at 1 kHz with
// window 500, 0.25 deg with 5000). Returns an advice message when `window` samples at `rate_hz`
// last less than 3.5 s (at 200 Hz, 2.5 s: 1 deg wobble 2.9 deg RMSE, 1.75 with 1000) or more than
// 30 s, else an empty string.
std::string window_duration_advice(int window, double rate_hz);

class ParameterFitter {
 public:
  // `zero`: the joint's zero (PipelineParams::zero), for the auto flexion sign's neutral pose:
  // the explicit interval when given, else the first standing span (when enabled).
  ParameterFitter(const FitterParams& params, const JointZero& zero);

  // Pushes sample k (k = number of samples pushed before). Returns the update of the boundary that
  // ended at sample k-2, if there is one.
  std::optional<ParamsUpdate> push(const ImuPairSample& sample);
  // End of stream: returns the updates of the boundaries whose look-ahead never arrived.
  std::vector<ParamsUpdate> finish();

  // The parameters in use: sample counts are filled in once the rate is known (rate_known()).
  const FitterParams& params() const { return p_; }
  bool rate_known() const { return grid_.has_value(); }
  // The boundary grid, once the rate is known (boundary_grid.hpp).
  const std::optional<BoundaryGrid>& grid() const { return grid_; }
  std::uint64_t samples_pushed() const { return state_.pushed; }
  // Everything the fitter has changed since construction (buffers, estimate, slip detection).
  const FitterState& state() const { return state_; }
  // Allocates the sample window's next block ahead of need (SampleWindow::prepare_ahead), for a
  // caller with idle time. Changes no result. True if it allocated.
  bool prepare_window() { return state_.window.prepare_ahead(); }

 private:
  std::optional<ParamsUpdate> on_sample(const DerivedSample& d);
  void install_grid(const BoundaryGrid& g);

  // One boundary (process_boundary) and its steps, in order of precedence.
  ParamsUpdate process_boundary(std::uint64_t b);
  ParamsUpdate boundary_update(std::uint64_t b, bool is_window) const;
  void show_estimate_in_use(ParamsUpdate& u) const;
  std::optional<ParamsUpdate> refit_after_slip(std::uint64_t b, ParamsUpdate& u);
  std::optional<ParamsUpdate> grow_post_slip_refit(std::uint64_t b, const ParamsUpdate& u);
  std::optional<ParamsUpdate> fast_start(std::uint64_t b, const ParamsUpdate& u);
  ParamsUpdate scheduled_window(std::uint64_t b, ParamsUpdate u);
  // What a slip refit replaces: put back when the refit is no better than it (it was no slip).
  struct EstimateInUse {
    JointParams params;
    std::uint64_t version = 0;
    double baseline_cost_j = 0.0;  // rad/s
  };
  // The whole estimate, for putting back a refit that was set aside (slip_in_window).
  struct EstimateSnapshot {
    EstimateInUse in_use;
    Eigen::Matrix4d cov_j;
    Eigen::Matrix<double, 6, 6> cov_o;
  };
  EstimateSnapshot snapshot() const;
  void restore(const EstimateSnapshot& s);
  struct SlipMotion {
    bool found = false;
    std::uint64_t first = 0, last = 0;  // samples
  };
  SlipMotion slip_motion(std::uint64_t lo, std::uint64_t b, const JointParams& old_p, const JointParams& refit) const;
  std::optional<ParamsUpdate> slip_in_window(std::uint64_t b, std::uint64_t first, const EstimateSnapshot& before,
                                             const ParamsUpdate& regular);
  // Marks a slip starting at sample `start` (the block check or slip_in_window): the refit skips
  // slip_settle_s from it and waits for slip_min_refit_s of data after that.
  void arm_slip(std::int64_t start, std::uint64_t b);
  void end_slip_detection();

  void monitor_slip(std::uint64_t b);
  std::int64_t slip_change_point(const JointParams& old_p, const JointParams& new_p,
                                 std::uint64_t b) const;

  // One fit (fit_range) and its steps.
  enum class FitMode { First, Regular, Slip };
  // Fits [first, last]; fills u and returns true when the fit was accepted and installed.
  // min_info: the information a First / Slip fit needs (default min_axis_info).
  bool fit_range(std::uint64_t first, std::uint64_t last, FitMode mode, ParamsUpdate& u, double min_info = -1.0);
  // The sensor offsets o_t, o_s (m) a position fit starts from.
  struct Offsets {
    Vec3 o_t;
    Vec3 o_s;
  };
  bool both_sensors_move(const SampleSpan& w) const;
  bool residual_too_large(const AxisFit& af) const;
  AxisFit fit_axes_for(FitMode mode, const SampleSpan& w) const;
  bool confirms_estimate_in_use(const AxisFit& af, ParamsUpdate& u) const;
  bool smoothed_cost_improves(std::uint64_t first, std::uint64_t last, const AxisFit& af) const;
  bool smoothed_rms_below(std::uint64_t first, std::uint64_t last, const JointParams& axes, const JointParams& than,
                          double fraction) const;
  Offsets offsets_in_use() const;  // zero before the first fit
  JointParams continued_axes(const AxisFit& af) const;
  JointParams axes_with_signs(const SampleSpan& w, FitMode mode, const Offsets& o0, AxisFit& af,
                              ParamsUpdate& u) const;
  int global_axis_sign(const SampleSpan& w, FitMode mode, const JointParams& np) const;
  PositionFit fit_positions_for(const SampleSpan& raw, FitMode mode, const Offsets& o0, const JointParams& np) const;
  bool usable_positions(const PositionFit& pf) const;
  void install(const JointParams& np, const AxisFit& af, FitMode mode, const Eigen::Matrix<double, 6, 6>* fitted_cov_o,
               ParamsUpdate& u);

  // Samples [first, last] twice: a smoothed copy (gyros, accelerometers and gyro derivatives) and
  // pointers to the rows of a fit, smoothed and as received.
  struct Span {
    std::vector<DerivedSample> smoothed_copy;  // owns the smoothed samples
    SampleSpan smoothed;  // pointers into smoothed_copy: axis fit, sign resolution, slip monitor
    SampleSpan raw;       // the samples as received: position fit (o feeds the fusion's raw data)
  };
  // [first, last] smoothed; the pointer vectors hold every stride-th sample counted back from last.
  // half_width_s: the moving mean's half-width, axis_smoothing_s when negative.
  Span span(std::uint64_t first, std::uint64_t last, int stride = 1, double half_width_s = -1.0) const;
  void describe_span(const Span& sw, ParamsUpdate& u) const;  // its samples and cost_j, whatever the stride
  double zero_interval_mean(const JointParams& p) const;

  FitterParams given_;    // as constructed (durations not yet in samples)
  FitterParams p_;        // in use; sample counts filled in once the grid is known
  JointZero zero_;
  std::optional<BoundaryGrid> grid_;  // none until the rate is known
  FitterState state_;
};

}  // namespace jointflow
