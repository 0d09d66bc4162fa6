#pragma once
// One call computing every accuracy figure of an angle series against a reference, as
// jointflow-eval prints them and as the accuracy tests assert them. DDS-free, STL only.
#include <cstddef>
#include <string>
#include <vector>

#include "jointflow/eval/metrics.hpp"
#include "jointflow/eval/recovery.hpp"
#include "jointflow/eval/series.hpp"
#include "jointflow/status.hpp"

namespace jointflow::eval {

struct EvalOptions {
  double exclude_first_s = 0.0;       // s, dropped from the start (measured from the first time
                                      // stamp of the estimate series, NaN or not)
  bool allow_sign_flip = false;       // also try est ~ -ref + offset, keep the better
  double moving_window_s = 1.0;       // s, window of the moving RMS error
  double recovery_threshold_deg = 5.0;  // deg, moving RMS below which the estimate has recovered
  std::vector<double> events_s;       // s, event times (e.g. slips) for recovery times
  AlignOptions align;
};

struct EvalReport {
  std::size_t n_est = 0;            // samples in the estimate series
  std::size_t n_used = 0;           // samples compared (aligned, finite, after exclusion)
  double t_first_s = kNaN;          // s, first compared sample
  double t_last_s = kNaN;           // s, last compared sample
  OffsetFit fit;                    // sign, offset (deg), offset-removed RMSE (deg)
  double pearson_r = kNaN;          // of est and sign * ref (so a flipped sign reads positive)
  MaxError max_error;               // after offset, deg
  double abs_rmse_deg = kNaN;       // deg, no offset removed (with fit.sign)
  std::vector<Recovery> recoveries; // one per event
  // Series for plots: the compared samples, their error (deg) and trailing moving RMS (deg).
  AlignedPair pair;
  std::vector<double> error_deg;
  std::vector<double> moving_rms_deg;
};

// Aligns, excludes, fits the offset (and sign), and computes all metrics. Fails with
// InvalidArgument when fewer than 2 samples remain to compare.
Result<EvalReport> evaluate(const Series& est_deg, const Series& ref_deg, const EvalOptions& opt);

}  // namespace jointflow::eval
