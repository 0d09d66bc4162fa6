#pragma once
// FitterState: everything ParameterFitter changes while it runs, kept apart from its tunables
// (FitterParams) so the next engineer can see, copy, inspect or reset the state in one place.
// Sample indices are 0-based counts of paired samples pushed; -1 means "none".
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "jointflow/gyro_derivative.hpp"
#include "jointflow/params_update.hpp"
#include "jointflow/sample_rate.hpp"
#include "jointflow/sample_window.hpp"
#include "jointflow/types.hpp"
#include "jointflow/zero_calibration.hpp"

namespace jointflow {

// Slip detection and the post-slip refit schedule.
struct SlipState {
  int elevated_run = 0;               // consecutive check blocks whose e_j RMS was elevated
  std::int64_t elevated_first = -1;   // sample: first sample of that run's first block
  std::int64_t start = -1;            // sample: detected slip start, awaiting post-slip data
  std::int64_t fit_first = -1;        // sample: first sample the slip refit may use
  std::int64_t post_slip_first = -1;  // sample: windows never reach back before it
  std::uint64_t last_refit_len = 0;   // samples in the last post-slip refit (doubling schedule)
  std::uint64_t min_refit = 0;        // samples of post-slip data the first refit needs
  std::int64_t change_point = -1;     // sample: where the last slip refit's parameters took over
  bool found_by_refit = false;        // the pending slip came from a window's refit (slip_in_window)
};

struct FitterState {
  explicit FitterState(std::size_t window_capacity) : window(window_capacity) {}

  // --- Sample buffers ---
  DerivativeDelayLine delay;                  // 2-sample look-ahead of the gyro derivative
  RateProbe rate;                             // the data's rate from the first time stamps
  std::vector<DerivedSample> before_rate;     // samples derived before the rate was known
  SampleWindow window;                        // last samples with derivatives (ring)
  std::vector<DerivedSample> zero_samples;    // samples inside the zero-reference interval
  StillSpanDetector standing;                 // FitterParams::standing (when no zero interval)

  // --- Counters ---
  std::uint64_t pushed = 0;        // samples pushed
  std::uint64_t window_count = 0;  // scheduled windows closed

  // --- The estimate in use ---
  bool has_params = false;
  JointParams current;             // j (unit), o (m) of both sensors
  std::uint64_t version = 0;       // +1 whenever `current` changes
  FitStatus last_status = FitStatus::Initialising;
  Eigen::Matrix4d cov_j = Eigen::Matrix4d::Identity();                  // posterior of Psi_j, rad^2
  Eigen::Matrix<double, 6, 6> cov_o = Eigen::Matrix<double, 6, 6>::Identity();  // of Psi_o, m^2
  double baseline_cost_j = 0.0;    // rad/s, RMS e_j of the last accepted fit

  SlipState slip;
  // Fast start: after the first fit, refits at every check boundary up to this sample.
  std::int64_t settle_until = -1;
};

}  // namespace jointflow
