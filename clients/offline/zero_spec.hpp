#pragma once
// --zero-at T0:T1[=DEG]: a time interval (s) during which the joint is known to be at DEG
// degrees (default 0), which makes the output angle absolute instead of relative.
// --zero-standing[=DEG]: the first still span is taken as DEG degrees (zero_calibration.hpp).
#include <string>

#include "jointflow/fitter.hpp"

namespace jointflow::offline {

// Parses the option value; on failure returns false and explains why in `error`.
bool parse_zero_spec(const std::string& text, ZeroReference& out, std::string& error);

// --zero-standing[=DEG] with --zero-still-s S: automatic standing calibration at DEG degrees.
bool parse_standing_spec(const std::string& deg_text, double min_still_s, StandingZero& out, std::string& error);

}  // namespace jointflow::offline
