#include "zero_spec.hpp"

#include <charconv>
#include <cmath>
#include <string_view>

namespace jointflow::offline {

namespace {

bool parse_number(std::string_view s, double& v) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  return res.ec == std::errc() && res.ptr == s.data() + s.size() && std::isfinite(v);
}

}  // namespace

Result<ZeroReference> parse_zero_spec(const std::string& text) {
  const std::string form = " (expected T0:T1 or T0:T1=DEG, times in s, e.g. 0.5:2.5=10)";
  std::string_view s = text;
  std::string_view deg_part;
  if (const std::size_t eq = s.find('='); eq != std::string_view::npos) {
    deg_part = s.substr(eq + 1);
    s = s.substr(0, eq);
    if (deg_part.empty()) {
      return Status::invalid("--zero-at '" + text + "': missing DEG after '='" + form);
    }
  }
  const std::size_t colon = s.find(':');
  if (colon == std::string_view::npos) {
    return Status::invalid("--zero-at '" + text + "': missing ':' between T0 and T1" + form);
  }
  ZeroReference z;
  z.enabled = true;
  if (!parse_number(s.substr(0, colon), z.t0)) {
    return Status::invalid("--zero-at '" + text + "': T0 is not a finite number" + form);
  }
  if (!parse_number(s.substr(colon + 1), z.t1)) {
    return Status::invalid("--zero-at '" + text + "': T1 is not a finite number" + form);
  }
  if (!deg_part.empty() && !parse_number(deg_part, z.angle_deg)) {
    return Status::invalid("--zero-at '" + text + "': DEG is not a finite number" + form);
  }
  if (!(z.t0 < z.t1)) {
    return Status::invalid("--zero-at '" + text + "': T0 must be less than T1");
  }
  return z;
}

Result<StandingZero> parse_standing_spec(const std::string& deg_text, double min_still_s) {
  StandingZero z;
  z.enabled = true;
  if (!parse_number(deg_text, z.angle_deg)) {
    return Status::invalid("--zero-standing '" + deg_text + "': DEG is not a finite number (expected --zero-standing or --zero-standing=DEG)");
  }
  z.min_still_s = min_still_s;
  if (const Status s = validate(z); !s) {
    return Status::invalid((std::isfinite(min_still_s) && min_still_s > 0.0 && min_still_s <= 60.0 ? "--zero-standing: "
                                                                                       : "--zero-still-s: ") +
            s.message());
  }
  return z;
}

Result<RezeroSpec> parse_rezero_spec(const std::string& text) {
  const std::string form = " (expected T[:DEG[:LAST_S]] with T in s, or @N[:DEG[:LAST_S]] with N a sample index)";
  std::string_view s = text;
  std::string_view parts[3];
  int n = 0;
  while (n < 3) {
    const std::size_t colon = s.find(':');
    parts[n++] = s.substr(0, colon);
    if (colon == std::string_view::npos) break;
    s = s.substr(colon + 1);
    if (n == 3) {
      return Status::invalid("--rezero-at '" + text + "': too many ':'" + form);
    }
  }
  RezeroSpec r;
  std::string_view at = parts[0];
  if (!at.empty() && at.front() == '@') {
    at.remove_prefix(1);
    r.by_index = true;
    const auto res = std::from_chars(at.data(), at.data() + at.size(), r.index);
    if (at.empty() || res.ec != std::errc() || res.ptr != at.data() + at.size()) {
      return Status::invalid("--rezero-at '" + text + "': N is not a sample index" + form);
    }
  } else if (!parse_number(at, r.t)) {
    return Status::invalid("--rezero-at '" + text + "': T is not a finite number" + form);
  }
  if (n > 1 && !parse_number(parts[1], r.angle_deg)) {
    return Status::invalid("--rezero-at '" + text + "': DEG is not a finite number" + form);
  }
  if (n > 2 && !parse_number(parts[2], r.last_s)) {
    return Status::invalid("--rezero-at '" + text + "': LAST_S is not a finite number" + form);
  }
  ZeroCommand c;
  c.angle_deg = r.angle_deg;
  c.last_s = r.last_s;
  if (const Status v = validate(c); !v) {
    return Status::invalid("--rezero-at '" + text + "': " + v.message());
  }
  return r;
}

}  // namespace jointflow::offline
