#include "jointflow/zero_calibration.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace jointflow {

namespace {
constexpr double kGravity = 9.81;           // m/s^2
constexpr std::size_t kMaxSpanSamples = 200000;  // bound on the stored span (60 s at 3.3 kHz)
}  // namespace

const char* to_string(ZeroSource source) {
  switch (source) {
    case ZeroSource::Uncalibrated: return "uncalibrated";
    case ZeroSource::Standing: return "standing";
    case ZeroSource::ZeroAt: return "zero_at";
    case ZeroSource::Command: return "command";
  }
  return "unknown";
}

const char* zero_source_name(int code, const char* none) {
  return code >= 0 && code <= static_cast<int>(ZeroSource::Command) ? to_string(static_cast<ZeroSource>(code))
                                                                     : none;
}

int zero_precedence(ZeroSource source) { return static_cast<int>(source); }

const std::vector<ParamRange>& zero_reference_ranges() {
  static const std::vector<ParamRange> t = {
      {"t0", -1e10, 1e10, "s"},
      {"t1", -1e10, 1e10, "s"},
      {"angle_deg", -360, 360, "deg"},
  };
  return t;
}

Status validate(const JointZero& z) {
  if (z.at.enabled) {
    for (const auto& [name, v] : {std::pair<const char*, double>{"t0", z.at.t0}, {"t1", z.at.t1},
                                  {"angle_deg", z.at.angle_deg}}) {
      if (Status st = check_range(*find_range(zero_reference_ranges(), name), v); !st)
        return Status::invalid("zero." + st.message());
    }
    if (!(z.at.t1 > z.at.t0)) return Status::invalid("zero reference needs t0 < t1");
  }
  return validate(z.standing);
}

Status validate(const StandingZero& p) {
  if (!p.enabled) return Status::ok();
  if (!(std::isfinite(p.angle_deg) && std::abs(p.angle_deg) <= 360.0))
    return Status::invalid("auto_standing.angle_deg must be a finite angle in [-360, 360] deg");
  if (!(p.min_still_s > 0.0 && p.min_still_s <= 60.0))
    return Status::invalid("auto_standing.min_still_s must be in (0, 60] s (got " + std::to_string(p.min_still_s) + ")");
  if (!(p.max_gyro > 0.0 && p.max_gyro <= 5.0))
    return Status::invalid("auto_standing.max_gyro must be in (0, 5] rad/s");
  if (!(p.max_acc_dev > 0.0 && p.max_acc_dev <= 20.0))
    return Status::invalid("auto_standing.max_acc_dev must be in (0, 20] m/s^2");
  return Status::ok();
}

Status validate(const ZeroCommand& c) {
  if (!(std::isfinite(c.angle_deg) && std::abs(c.angle_deg) <= 360.0))
    return Status::invalid("zero command angle must be a finite angle in [-360, 360] deg");
  if (!(c.last_s > 0.0 && c.last_s <= 60.0)) return Status::invalid("zero command last_s must be in (0, 60] s");
  return Status::ok();
}

bool StillSpanDetector::is_still(const DerivedSample& d, const StandingZero& p) {
  const auto still = [&](const Vec3& g, const Vec3& a) {
    return g.allFinite() && a.allFinite() && g.norm() < p.max_gyro && std::abs(a.norm() - kGravity) < p.max_acc_dev;
  };
  return still(d.pair.gyr_t, d.pair.acc_t) && still(d.pair.gyr_s, d.pair.acc_s);
}

bool StillSpanDetector::push(const DerivedSample& d) {
  if (!p_.enabled || found_) return false;
  if (!is_still(d, p_)) {
    run_.clear();
    return false;
  }
  run_.push_back(d);
  if (d.pair.t - run_.front().pair.t >= p_.min_still_s || run_.size() >= kMaxSpanSamples) {
    found_ = true;
    return true;
  }
  return false;
}

}  // namespace jointflow
