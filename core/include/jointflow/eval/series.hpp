#pragma once
// Time series and their alignment, for comparing an estimated angle with a reference.
// DDS-free, STL only. Times are in seconds; values carry whatever unit the caller uses
// (the evaluation tools use degrees throughout).
#include <cstddef>
#include <limits>
#include <vector>

namespace jointflow::eval {

// One sampled signal. t must be non-decreasing (s). v may contain NaN ("no value here").
struct Series {
  std::vector<double> t;  // s
  std::vector<double> v;  // any unit (deg in the eval tools)
  std::size_t size() const { return t.size(); }
};

// An estimate and a reference on the same time stamps, with no NaN left in either.
struct AlignedPair {
  std::vector<double> t;    // s, the estimate's time stamps that survived
  std::vector<double> est;  // estimate at t
  std::vector<double> ref;  // reference interpolated onto t
  std::size_t size() const { return t.size(); }
};

struct AlignOptions {
  // Largest gap (s) between the two reference samples bracketing an estimate time across which
  // linear interpolation is trusted. Inf = always interpolate. The bracketing samples must both be
  // finite in any case, so a NaN hole in the reference is never bridged.
  double max_ref_gap_s = std::numeric_limits<double>::infinity();
  // Tolerance (s) for an estimate time that lies just outside the reference's time span (for
  // example rounding of the last sample's time stamp); such a time takes the end value.
  double edge_tolerance_s = 1e-9;
};

// Linear interpolation of `ref` at time `t` (s). NaN when t is outside ref's span (beyond
// edge_tolerance_s), when either bracketing sample is NaN, or when they are farther apart than
// max_ref_gap_s. An exact hit on a reference sample returns that sample.
double interpolate_at(const Series& ref, double t, const AlignOptions& opt = {});

// Interpolates the reference onto every estimate time and keeps only the samples where both the
// estimate and the interpolated reference are finite. Order of `est` is preserved.
AlignedPair align_by_time(const Series& est, const Series& ref, const AlignOptions& opt = {});

// Keeps the samples with t >= t_start_s (s). Used to exclude an initial span: the caller passes
// the first time of the estimate series plus the span to drop (e.g. 8 s of initialisation).
AlignedPair drop_before(const AlignedPair& p, double t_start_s);

}  // namespace jointflow::eval
