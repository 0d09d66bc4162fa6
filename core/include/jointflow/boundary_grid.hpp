#pragma once
// The fitter's boundary grid: the sample counts a stream's boundaries follow, derived once from
// the fitter's parameters and the stream's rate (as vqf derives its coefficients in setup()).
//
// A boundary ends at every check_every-th sample (the slip check and the parameter updates), a
// scheduled window at every hop-th one (check_every divides hop). The fitter (ParameterFitter),
// the fusion service (which adopts the fitter's updates at the same boundaries without seeing the
// fitter) and core::Pipeline all take the grid from here, so they cannot disagree on it.
//
// When a count is a duration (FitterParams::check_every or window 0), the grid needs the stream's
// rate, measured from its first time stamps (sample_rate.hpp): the fitter and the fusion measure
// it on the same samples, and no boundary falls before it is known (validate(FitterParams)).
#include <cstdint>
#include <optional>

namespace jointflow {

struct FitterParams;  // jointflow/fitter.hpp (which holds a BoundaryGrid)

class BoundaryGrid {
 public:
  // The grid of `given` (FitterParams as configured) for a stream at `rate_hz` (Hz, measured from
  // its first time stamps). `given` must have passed validate(FitterParams).
  static BoundaryGrid for_rate(const FitterParams& given, double rate_hz);
  // The grid as soon as it can be known: right away when every count is given in samples (the
  // rate does not matter: kFallbackRateHz is used), else once `measured_rate_hz` is known.
  static std::optional<BoundaryGrid> once_known(const FitterParams& given,
                                                std::optional<double> measured_rate_hz);

  // The grid of parameters whose counts are already filled in (resolved_for_rate(given, rate_hz)).
  static BoundaryGrid of_resolved(const FitterParams& resolved, double rate_hz);

  double rate_hz() const { return rate_hz_; }           // Hz the counts were derived at
  std::uint64_t check_every() const { return check_every_; }  // samples per boundary, >= 1
  std::uint64_t hop() const { return hop_; }            // samples per scheduled window, multiple of check_every
  std::uint64_t window() const { return window_; }      // samples of one fitted window

  // Whether the boundary ends with sample `index` (0-based, counted from the stream's first).
  bool is_boundary(std::uint64_t index) const { return (index + 1) % check_every_ == 0; }
  // Whether that boundary is also a scheduled window's end.
  bool is_window(std::uint64_t index) const { return (index + 1) % hop_ == 0; }
  // 0-based index, on the grid, of the boundary ending with sample `index` (is_boundary(index)).
  std::uint64_t boundary_index(std::uint64_t index) const { return (index + 1) / check_every_ - 1; }

 private:
  BoundaryGrid(const FitterParams& resolved, double rate_hz);
  double rate_hz_;
  std::uint64_t check_every_;
  std::uint64_t hop_;
  std::uint64_t window_;
};

}  // namespace jointflow
