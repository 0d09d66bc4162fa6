#pragma once
// The plausibility limits of the config (idl/config.proto: Sensor.limits, Config.input_limits):
// resolution per sensor, and their check at load. Kept apart from config.cpp's other checks.
#include <functional>
#include <string>

#include "config.pb.h"
#include "jointflow/input_guard.hpp"
#include "jointflow/status.hpp"

namespace jointflow::svc {

struct LoadedConfig;

// Limits of sensor `id`, field by field: its own Sensor.limits, else Config.input_limits, else the
// core defaults (35 rad/s, 16 g). An unknown id gets Config.input_limits / defaults.
InputLimits sensor_input_limits(const config::Config& c, const std::string& id);

// "file:line:col" of `field` of sensor[i].limits (i >= 0) or of input_limits (i = -1).
using LimitsLocator = std::function<std::string(int sensor_index, const char* field)>;

// Ok, or the first bad limit as InvalidArgument
// "file:line:col: sensor[1].limits.max_gyro_rad_s: must be ...".
Status check_input_limits_config(const config::Config& c, const LimitsLocator& at);

// Sets every joint's core input guard (PipelineParams::input) to its two sensors' limits.
void apply_input_limits(LoadedConfig& cfg);

}  // namespace jointflow::svc
