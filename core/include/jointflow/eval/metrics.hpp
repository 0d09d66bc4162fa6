#pragma once
// Accuracy metrics of an estimated angle against a reference (both in degrees, aligned on the
// same time stamps by align_by_time). DDS-free, STL only.
//
// Conventions:
//  - error e(k) = est(k) - (sign * ref(k) + offset), in deg.
//  - offset: the one constant that minimises the sum of squared errors for the given sign, i.e.
//    offset = mean(est - sign * ref). Removing it is how the paper compares (the reference's zero
//    is arbitrary).
//  - sign: +1, or -1 when the caller allows the opposite sign (robot joints whose reference counts
//    the other way). The sign with the smaller offset-removed RMSE wins; a tie keeps +1.
#include <cstddef>
#include <limits>
#include <vector>

#include "jointflow/eval/series.hpp"

namespace jointflow::eval {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The best constant offset (and sign) mapping the reference onto the estimate.
struct OffsetFit {
  int sign = 1;                // +1 or -1, applied to the reference
  double offset_deg = kNaN;    // deg, added to sign * ref
  double rmse_deg = kNaN;      // deg, RMS of est - (sign * ref + offset)
};

// Offset-removed RMSE for a fixed sign (+1 or -1). NaN fields on empty input.
OffsetFit fit_offset(const AlignedPair& p, int sign = 1);
// As fit_offset, trying both signs when allow_sign_flip, keeping the one with the lower RMSE.
OffsetFit fit_offset_best_sign(const AlignedPair& p, bool allow_sign_flip);

// Per-sample error est - (sign * ref + offset), deg.
std::vector<double> errors(const AlignedPair& p, const OffsetFit& f);

// Pearson correlation coefficient of est and ref (dimensionless, in [-1, 1]). NaN when fewer
// than two samples or when either series is constant.
double pearson_r(const std::vector<double>& a, const std::vector<double>& b);

// Root mean square of a vector (same unit as its values). NaN on empty input.
double rms(const std::vector<double>& v);

// Absolute RMSE, deg: RMS of est - sign * ref with NO offset removed. Meaningful when the
// estimate was made absolute by a zero reference (neutral pose).
double absolute_rmse(const AlignedPair& p, int sign = 1);

// Largest absolute value of an error vector and where it happened.
struct MaxError {
  double abs_deg = kNaN;  // deg, max |e|
  double t_s = kNaN;      // s, time of that sample
  std::size_t index = 0;  // index into the aligned pair
};
MaxError max_abs_error(const std::vector<double>& t, const std::vector<double>& e);

}  // namespace jointflow::eval
