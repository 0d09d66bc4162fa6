#pragma once
// What the parameter fitter hands to the angle fusion at a batch boundary.
#include <cstdint>
#include <string>

#include "jointflow/types.hpp"

namespace jointflow {

// Why the parameters at a boundary are what they are.
enum class FitStatus : std::uint8_t {
  Initialising = 0,  // no informative window yet: there are no parameters to use
  Fitted = 1,        // this window was fitted and accepted
  Held = 2,          // this window lacked excitation (or its fit was rejected): previous parameters kept
  SlipRefit = 3,     // a sensor slip was detected; parameters refitted on post-slip data only
};
const char* to_string(FitStatus status);
// Name of a wire code of FitStatus (JointParameters.status), or `none` when it is not one.
const char* fit_status_name(int code, const char* none = "unknown");

// Kind of boundary. Every boundary of the fitter's grid produces exactly one ParamsUpdate so a
// consumer in lockstep knows, for each boundary, that nothing else is coming for it.
enum class BoundaryKind : std::uint8_t {
  Window = 0,  // a scheduled window (every `hop` samples): one per window, fitted or held
  Check = 1,   // a slip-check boundary between windows (slip refits happen here); the parameters
               // changed iff the version did. Status repeats the last window's outcome.
};

struct ParamsUpdate {
  std::uint64_t version = 0;          // monotonic; increases whenever `params` change. 0 = none yet
  std::uint64_t boundary_index = 0;   // 0-based index of this boundary on the fitter's grid
  std::uint64_t boundary_sample = 0;  // index of the last sample covered; applies from the next one
  std::uint64_t window_index = 0;     // count of scheduled windows so far (Window kind) or last one
  BoundaryKind kind = BoundaryKind::Window;
  FitStatus status = FitStatus::Initialising;
  bool has_params = false;            // false until the first informative window
  JointParams params;
  std::uint64_t fit_first_sample = 0; // samples actually used by the fit (inclusive range)
  std::uint64_t fit_last_sample = 0;
  double t_begin = 0.0;               // s, time span of the fitted samples
  double t_end = 0.0;
  double cost_j = 0.0;                // RMS of e_j over the fitted samples, rad/s
  double cost_o = 0.0;                // RMS of e_o over the fitted samples, m/s^2
  double axis_info = 0.0;             // (rad/s)^2, smallest eigenvalue of H^T H / N (excitation)
  // When status == SlipRefit: first sample believed to be after the slip began. The fusion
  // re-integrates from there with the new parameters so the angle keeps its pre-slip zero.
  std::int64_t slip_sample = -1;
  std::string note;                   // human-readable reason when held/rejected (may be empty)
};

}  // namespace jointflow
