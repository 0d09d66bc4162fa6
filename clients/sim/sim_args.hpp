#pragma once
// Parsers for the compound command-line values of jointflow-sim ("T:40:50", "1,2,3", "30:5").
// Each returns false and fills `error` with a message that quotes the bad text.
#include <string>

#include "jointflow/sim/sim_params.hpp"

namespace jointflow::sim_cli {

// "SENSOR:TIME_S:ANGLE_DEG[:DURATION_S]", SENSOR = T or S (case-insensitive).
bool parse_slip(const std::string& text, sim::SlipEvent* out, std::string* error);
// "TIME_S:DURATION_S".
bool parse_pause(const std::string& text, sim::PauseEvent* out, std::string* error);
// "TIME_S:DURATION_S[:AMPLITUDE_DEG[:FREQ_HZ]]".
bool parse_knee_swing(const std::string& text, sim::KneeSwingEvent* out, std::string* error);
// "X,Y,Z", three finite numbers.
bool parse_vec3(const std::string& text, Vec3* out, std::string* error);

}  // namespace jointflow::sim_cli
