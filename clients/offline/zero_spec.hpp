#pragma once
// --zero-at T0:T1[=DEG]: a time interval (s) during which the joint is known to be at DEG
// degrees (default 0), which makes the output angle absolute instead of relative.
// --zero-standing[=DEG]: the first still span is taken as DEG degrees (zero_calibration.hpp).
#include <cstdint>
#include <string>

#include "jointflow/fitter.hpp"
#include "jointflow/status.hpp"

namespace jointflow::offline {

// Parses the option value; on failure the Status says why, in the option's terms.
Result<ZeroReference> parse_zero_spec(const std::string& text);

// --zero-standing[=DEG] with --zero-still-s S: automatic standing calibration at DEG degrees.
Result<StandingZero> parse_standing_spec(const std::string& deg_text, double min_still_s);

// --rezero-at T[:DEG[:LAST_S]] or @N[:DEG[:LAST_S]]: a run-time re-zero as jointflow-ctl sends it
// (zero_command.hpp), at the first sample whose time is >= T s, or at sample index N (the index
// the fusion service echoes in its command result). DEG defaults to 0 deg, LAST_S to 1 s.
struct RezeroSpec {
  bool by_index = false;
  double t = 0.0;           // s (by time)
  std::uint64_t index = 0;  // sample index (by index)
  double angle_deg = 0.0;   // deg
  double last_s = 1.0;      // s, span of past outputs averaged
};
Result<RezeroSpec> parse_rezero_spec(const std::string& text);

}  // namespace jointflow::offline
