#include "jointflow/angle_status.hpp"

namespace jointflow {

AngleStatus decide_angle_status(const AngleStatusInputs& in) {
  if (in.sensor_lost) return AngleStatus::SensorLost;
  if (!in.has_params) return AngleStatus::Initialising;
  if (in.freshness == ParamsFreshness::Stale) return AngleStatus::Stale;
  switch (in.fit_status) {
    case FitStatus::SlipRefit: return AngleStatus::SlipRecovery;
    case FitStatus::Held: return AngleStatus::Held;
    // Fitted; Initialising never comes with parameters (AngleFusion::adopt ignores such updates).
    default: return AngleStatus::Tracking;
  }
}

const char* to_string(AngleStatus status) {
  switch (status) {
    case AngleStatus::Initialising: return "initialising";
    case AngleStatus::Tracking: return "tracking";
    case AngleStatus::Held: return "held";
    case AngleStatus::SlipRecovery: return "slip_recovery";
    case AngleStatus::Stale: return "stale";
    case AngleStatus::SensorLost: return "sensor_lost";
  }
  return "unknown";
}

const char* to_string(ParamsFreshness freshness) {
  return freshness == ParamsFreshness::Current ? "current" : "stale";
}

const char* angle_status_name(int code, const char* none) {
  return code >= 0 && code <= static_cast<int>(AngleStatus::SensorLost) ? to_string(static_cast<AngleStatus>(code))
                                                                        : none;
}

std::string angle_status_label(AngleStatus status, const std::string& lost_sensors) {
  if (status != AngleStatus::SensorLost) return to_string(status);
  std::string label = "sensor_lost:" + lost_sensors;
  for (char& c : label)
    if (c == ',' || c == '"' || c == '\n' || c == '\r') c = '_';
  return label;
}

}  // namespace jointflow
