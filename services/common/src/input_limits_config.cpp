#include "jointflow/svc/input_limits_config.hpp"

#include <cmath>

#include "jointflow/svc/config.hpp"

namespace jointflow::svc {

namespace {

void overlay(const config::InputLimits& m, InputLimits& l) {
  if (m.has_max_gyro_rad_s()) l.max_gyro_rad_s = m.max_gyro_rad_s();
  if (m.has_max_acc_m_s2()) l.max_acc_m_s2 = m.max_acc_m_s2();
}

// The same ranges as check_input_limits(), field by field, for a message naming the field.
Status check_fields(const config::InputLimits& m, const std::string& name, int index, const LimitsLocator& at) {
  if (m.has_max_gyro_rad_s() && !(m.max_gyro_rad_s() > 0.0 && m.max_gyro_rad_s() <= 1e4))
    return Status::invalid(at(index, "max_gyro_rad_s") + ": " + name +
                           ".max_gyro_rad_s: must be in (0, 1e4] rad/s (got " + std::to_string(m.max_gyro_rad_s()) +
                           ")");
  if (m.has_max_acc_m_s2() && !(m.max_acc_m_s2() > 0.0 && m.max_acc_m_s2() <= 1e5))
    return Status::invalid(at(index, "max_acc_m_s2") + ": " + name + ".max_acc_m_s2: must be in (0, 1e5] m/s^2 (got " +
                           std::to_string(m.max_acc_m_s2()) + ")");
  return Status::ok();
}

}  // namespace

InputLimits sensor_input_limits(const config::Config& c, const std::string& id) {
  InputLimits l;
  overlay(c.input_limits(), l);
  for (const auto& s : c.sensor())
    if (s.id() == id) overlay(s.limits(), l);
  return l;
}

Status check_input_limits_config(const config::Config& c, const LimitsLocator& at) {
  if (Status st = check_fields(c.input_limits(), "input_limits", -1, at); !st) return st;
  for (int i = 0; i < c.sensor_size(); ++i)
    if (Status st = check_fields(c.sensor(i).limits(), "sensor[" + std::to_string(i) + "].limits", i, at); !st)
      return st;
  return Status::ok();
}

void apply_input_limits(LoadedConfig& cfg) {
  for (auto& j : cfg.joints) {
    j.params.input.t = sensor_input_limits(cfg.pb, j.proximal);
    j.params.input.s = sensor_input_limits(cfg.pb, j.distal);
  }
}

}  // namespace jointflow::svc
