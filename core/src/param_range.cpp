#include "jointflow/param_range.hpp"

#include <cmath>
#include <cstdio>

namespace jointflow {

const ParamRange* find_range(const std::vector<ParamRange>& table, const std::string& field) {
  for (const ParamRange& r : table)
    if (field == r.field) return &r;
  return nullptr;
}

namespace {
// Whole numbers below 1e10 in full (2147483647, not 2.14748365e+09), others with 9 digits.
std::string number(double v) {
  char buf[64];
  if (std::isfinite(v) && std::fabs(v) < 1e10 && v == std::floor(v))
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

Status check_range(const ParamRange& r, double v) {
  if (v >= r.min && v <= r.max) return Status::ok();  // false for NaN
  return Status::invalid(std::string(r.field) + " must be in [" + number(r.min) + ", " + number(r.max) + "]" +
         (*r.unit ? " " : "") + r.unit + " (got " + number(v) + ")");
}

}  // namespace jointflow
