#pragma once
// ParameterFitter: the windowed online fit of the joint axis j and joint position o
// (paper Algorithm 3, eq. 8, with the fixes of METHOD-NOTES.md).
//
// Feed paired samples one at a time with push(). The fitter works on a grid of boundaries, one
// every `check_every` samples; every `hop`-th sample is also a scheduled window boundary. Because
// the gyro derivative needs two future samples, the update for the boundary that ends at sample b
// is returned by the push() of sample b+2 (or by finish()). Exactly one ParamsUpdate is returned
// per boundary.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "jointflow/params_update.hpp"
#include "jointflow/sample_window.hpp"
#include "jointflow/types.hpp"

namespace jointflow {

struct ZeroReference {
  bool enabled = false;
  double t0 = 0.0;          // s
  double t1 = 0.0;          // s
  double angle_deg = 0.0;   // deg, the joint angle during [t0, t1]
};

struct FitterParams {
  // --- Paper parameters (Algorithm 2/3) ---
  int window = 500;         // s_w, samples per window (paper: 500)
  int order = 6;            // EKF iterations per window (paper: 6)
  int hop = 0;              // samples between scheduled fits; 0 = window (paper)
  double ekf_q = 1e-3;      // Q = q I, process noise per iteration (paper: 1e-3)
  double ekf_r = 1e-3;      // R = r I_N, pseudo-measurement noise (paper: 1e-3)
  double ekf_p0 = 1.0;      // P0 = p0 I (paper: 1)

  // --- Robustness (not in the paper; see METHOD-NOTES.md) ---
  int check_every = 25;          // samples between slip checks (boundary grid); must divide hop
  double min_gyro_rms = 0.2;     // rad/s, each sensor, below which a window is "standing still"
  double min_axis_info = 0.02;   // (rad/s)^2, smallest eigenvalue of H^T H / N for j (excitation)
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
  int slip_min_refit = 0;        // samples of post-slip data before the first refit; 0 = window/3
  int flexion_sign = 0;          // 0 = auto, +1 / -1 forces the sign convention
  ZeroReference zero;            // used by the auto flexion sign when a neutral pose is known

  int effective_hop() const { return hop > 0 ? hop : window; }
  int effective_min_refit() const { return slip_min_refit > 0 ? slip_min_refit : window / 3; }
};

class ParameterFitter {
 public:
  explicit ParameterFitter(const FitterParams& params);

  // Pushes sample k (k = number of samples pushed before). Returns the update of the boundary that
  // ended at sample k-2, if there is one.
  std::optional<ParamsUpdate> push(const ImuPairSample& s);
  // End of stream: returns the updates of the boundaries whose look-ahead never arrived.
  std::vector<ParamsUpdate> finish();

  const FitterParams& params() const { return p_; }
  std::uint64_t samples_pushed() const { return window_.size_total(); }

 private:
  ParamsUpdate process_boundary(std::uint64_t b);
  ParamsUpdate scheduled_window(std::uint64_t b, ParamsUpdate u);
  bool check_for_slip(std::uint64_t b);
  ParamsUpdate slip_refit(std::uint64_t b, ParamsUpdate u);
  bool fit_range(std::uint64_t first, std::uint64_t last, bool first_fit, ParamsUpdate& u);

  FitterParams p_;
  SampleWindow window_;
  std::uint64_t next_boundary_ = 0;  // index of the next boundary to process
  std::uint64_t window_count_ = 0;
  std::uint64_t version_ = 0;
  bool has_params_ = false;
  JointParams current_;
  double baseline_cost_j_ = 0.0;     // RMS e_j of the last accepted fit
  int global_sign_ = 0;              // settled flexion sign convention (+1 / -1), 0 = not yet
  // Slip state
  int elevated_run_ = 0;
  std::int64_t elevated_first_ = -1;  // first sample of the first elevated block of the run
  std::int64_t slip_start_ = -1;      // detected slip start, awaiting enough data for a refit
  std::int64_t post_slip_first_ = -1; // first sample usable after the last slip (for windows)
  std::uint64_t last_refit_len_ = 0;  // length of the last post-slip refit (growing schedule)
};

}  // namespace jointflow
