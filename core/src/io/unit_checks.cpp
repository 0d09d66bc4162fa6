#include "unit_checks.hpp"

#include <algorithm>
#include <cmath>

#include "time_checks.hpp"

namespace jointflow::io::detail {

namespace {

constexpr std::size_t kGyrT = 1, kAccT = 4, kGyrS = 7, kAccS = 10;  // first column of each triple
constexpr double kMaxPlausibleGyro = 35.0;                          // rad/s
constexpr double kGyroOutlierFraction = 0.01;
constexpr std::size_t kMinGyroOutliers = 3;
constexpr std::size_t kMinAccRows = 25;
// Time: the rates a file may have, and the "typical IMU" rates suggested units must give.
constexpr double kMinRateHz = 1.0, kMaxRateHz = 20000.0;
constexpr double kTypicalMinHz = 10.0, kTypicalMaxHz = 10000.0;
// deg/s declared on rad/s data: gyro rotation against accelerometer tilt, in blocks of 0.2 s.
constexpr double kTiltBlockS = 0.2;
constexpr double kMinTiltDeg = 45.0;       // below, too little motion to judge
constexpr double kMinRotationRatio = 0.2;  // 1.1..1.5 measured on the bundled recordings

double norm3(const RawTable& t, std::size_t c0, std::size_t r) {
  const double x = t.col[c0][r], y = t.col[c0 + 1][r], z = t.col[c0 + 2][r];
  return std::sqrt(x * x + y * y + z * z);
}

std::string triple(const RawTable& t, std::size_t c0) {
  return "columns '" + t.name[c0] + "', '" + t.name[c0 + 1] + "', '" + t.name[c0 + 2] + "'";
}

const char* sensor_of(std::size_t c0) { return c0 < kGyrS ? "thigh (T)" : "shank (S)"; }

void scale_triple(RawTable& t, std::size_t c0, double k) {
  for (std::size_t c = c0; c < c0 + 3; ++c)
    for (double& v : t.col[c]) v *= k;
}

void check_acc(const RawTable& t, const std::string& path, const CsvReadOptions& opt,
               std::size_t c0, std::vector<std::string>& problems) {
  // Rows of the first second, but never fewer than kMinAccRows (short or slow files).
  const double t_end = t.col[0][0] + 1.0;
  std::size_t n = 0;
  while (n < t.rows && t.col[0][n] < t_end) ++n;
  n = std::min(t.rows, std::max(n, kMinAccRows));
  std::vector<double> mag(n);
  for (std::size_t r = 0; r < n; ++r) mag[r] = norm3(t, c0, r);
  auto mid = mag.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(mag.begin(), mid, mag.end());
  const double med = *mid;  // m/s^2 as converted from the declared unit
  const double in_g = med / kStandardGravity;
  const std::string at = where_range(path, t.line[0], t.line[n - 1]) + ": " + sensor_of(c0) +
                         " accelerometer, " + triple(t, c0) + ": ";
  if (opt.acc_unit == AccUnit::MeterPerSec2 && in_g > 1.0 / 20.0 && in_g < 1.0 / 5.0)
    problems.push_back(at + "median |a| over the first second is " + num(med) +
                       " if read as m/s^2, but about 1 if read as g (gravity): the accelerometer "
                       "looks like it is in g; pass " + fill(opt.names.acc_unit, "g"));
  if (opt.acc_unit == AccUnit::G && in_g > 5.0 && in_g < 20.0)
    problems.push_back(at + "median |a| over the first second is " + num(in_g) +
                       " if read as g (" + num(med) +
                       " m/s^2): the accelerometer looks like it is in m/s^2 already; pass " +
                       fill(opt.names.acc_unit, "m/s2"));
}

void check_gyro_not_deg(const RawTable& t, const std::string& path, const CsvReadOptions& opt,
                        std::size_t c0, std::vector<std::string>& problems) {
  std::size_t count = 0;
  std::size_t first = 0;
  double peak = 0.0;
  for (std::size_t r = 0; r < t.rows; ++r) {
    const double g = norm3(t, c0, r);
    if (g <= kMaxPlausibleGyro) continue;
    if (count == 0) first = r;
    ++count;
    peak = std::max(peak, g);
  }
  const double frac = static_cast<double>(count) / static_cast<double>(t.rows);
  if (count < kMinGyroOutliers || frac < kGyroOutlierFraction) return;
  problems.push_back(where(path, t.line[first]) + ": " + sensor_of(c0) + " gyroscope, " +
                     triple(t, c0) + ": |w| exceeds " + num(kMaxPlausibleGyro) +
                     " rad/s (2000 deg/s) in " + std::to_string(count) + " rows (" +
                     num(100.0 * frac) + "%, peak " + num(peak) +
                     ", first at this line): the gyroscope looks like it is in deg/s; pass " +
                     fill(opt.names.gyro_unit, "deg/s"));
}

// With deg/s declared, rad/s data is 57x too small: the gyro then integrates to a small fraction
// of the tilt the accelerometer sees. Linear acceleration only adds apparent tilt and rotation
// about gravity only adds gyro rotation, so on real data the ratio is near or above 1.
void check_gyro_not_rad(const RawTable& t, const std::string& path, const CsvReadOptions& opt,
                        std::size_t g0, std::size_t a0, std::vector<std::string>& problems) {
  const double dt = median_dt(t.col[0]);
  if (!(dt > 0.0)) return;
  const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kTiltBlockS / dt)));
  const std::size_t blocks = t.rows / block;
  if (blocks < 2) return;
  double tilt = 0.0, rot = 0.0;
  Vec3 prev = Vec3::Zero();
  for (std::size_t b = 0; b < blocks; ++b) {
    Vec3 m = Vec3::Zero();
    for (std::size_t r = b * block; r < (b + 1) * block; ++r) {
      m += Vec3(t.col[a0][r], t.col[a0 + 1][r], t.col[a0 + 2][r]);
      if (b > 0) rot += norm3(t, g0, r) * (t.col[0][r] - t.col[0][r - 1]);
    }
    if (!(m.norm() > 0.0)) continue;
    m.normalize();
    if (b > 0 && prev.norm() > 0.0) tilt += std::acos(std::clamp(m.dot(prev), -1.0, 1.0));
    prev = m;
  }
  const double tilt_deg = tilt * 180.0 / kPi, rot_deg = rot * 180.0 / kPi;
  if (tilt_deg < kMinTiltDeg || rot_deg >= kMinRotationRatio * tilt_deg) return;
  problems.push_back(where_range(path, t.line[0], t.line[t.rows - 1]) + ": " + sensor_of(g0) +
                     " gyroscope, " + triple(t, g0) + ": read as deg/s it turns only " +
                     num(std::round(rot_deg)) + " deg in all while its accelerometer tilts by " +
                     num(std::round(tilt_deg)) +
                     " deg (a gyro in deg/s turns about as much as it tilts): the gyroscope "
                     "looks like it is in rad/s; pass " + fill(opt.names.gyro_unit, "rad/s"));
}

const char* unit_name(TimeUnit u) {
  switch (u) {
    case TimeUnit::Millisecond: return "ms";
    case TimeUnit::Microsecond: return "us";
    case TimeUnit::Nanosecond: return "ns";
    default: return "s";
  }
}

double seconds_per(TimeUnit u) {
  switch (u) {
    case TimeUnit::Millisecond: return 1e-3;
    case TimeUnit::Microsecond: return 1e-6;
    case TimeUnit::Nanosecond: return 1e-9;
    default: return 1.0;
  }
}

void check_time(const RawTable& t, const std::string& path, const CsvReadOptions& opt,
                std::vector<std::string>& problems) {
  const double dt = median_dt(t.col[0]);  // s, after conversion
  if (!(dt > 0.0)) return;
  const double rate = 1.0 / dt;
  if (rate >= kMinRateHz && rate <= kMaxRateHz) return;
  const double step_in_file = dt / seconds_per(opt.time_unit);
  std::string advice;
  for (TimeUnit u : {TimeUnit::Second, TimeUnit::Millisecond, TimeUnit::Microsecond, TimeUnit::Nanosecond}) {
    if (u == opt.time_unit) continue;
    const double r = 1.0 / (step_in_file * seconds_per(u));
    if (r < kTypicalMinHz || r > kTypicalMaxHz) continue;
    advice += std::string(advice.empty() ? "" : " or ") + "pass " + fill(opt.names.time_unit, unit_name(u)) +
              " if t is in " + unit_name(u) + " (" + num(std::round(r * 1000.0) / 1000.0) + " Hz)";
  }
  if (advice.empty()) advice = "no time unit gives a typical IMU rate (10..10000 Hz): check the time column";
  problems.push_back(where_range(path, t.line[0], t.line[t.rows - 1]) + ": column '" + t.name[0] +
                     "': the median time step is " + num(step_in_file) + " " + unit_name(opt.time_unit) +
                     ", a rate of " + num(rate) + " Hz, outside the plausible " + num(kMinRateHz) + ".." +
                     num(kMaxRateHz) + " Hz for IMU data; " + advice);
}

}  // namespace

void convert_to_si(RawTable& t, const CsvReadOptions& opt) {
  if (opt.time_unit != TimeUnit::Second) {
    // Division by the exact power of ten, not multiplication by its (inexact) inverse.
    const double k = opt.time_unit == TimeUnit::Millisecond   ? 1e3
                     : opt.time_unit == TimeUnit::Microsecond ? 1e6
                                                              : 1e9;
    for (double& v : t.col[0]) v /= k;
  }
  if (opt.gyro_unit == GyroUnit::DegPerSec) {
    scale_triple(t, kGyrT, kPi / 180.0);
    scale_triple(t, kGyrS, kPi / 180.0);
  }
  if (opt.acc_unit == AccUnit::G) {
    scale_triple(t, kAccT, kStandardGravity);
    scale_triple(t, kAccS, kStandardGravity);
  }
}

Status check_units(const RawTable& t, const std::string& path, const CsvReadOptions& opt) {
  if (t.rows == 0) return Status::ok();
  std::vector<std::string> problems;
  check_time(t, path, opt, problems);
  for (std::size_t c0 : {kAccT, kAccS}) check_acc(t, path, opt, c0, problems);
  if (opt.gyro_unit == GyroUnit::RadPerSec)
    for (std::size_t c0 : {kGyrT, kGyrS}) check_gyro_not_deg(t, path, opt, c0, problems);
  else
    for (auto [g0, a0] : {std::pair{kGyrT, kAccT}, std::pair{kGyrS, kAccS}})
      check_gyro_not_rad(t, path, opt, g0, a0, problems);
  if (problems.empty()) return Status::ok();
  std::string msg = problems.size() == 1 ? problems[0]
                                         : path + ": " + std::to_string(problems.size()) +
                                               " unit problems:";
  if (problems.size() > 1)
    for (const std::string& p : problems) msg += "\n  " + p;
  if (!opt.names.no_unit_check.empty()) {
    msg += problems.size() == 1 ? "" : "\n ";
    msg += " (if the units are right after all, " + opt.names.no_unit_check + " skips these checks)";
  }
  return Status::data(msg);
}

}  // namespace jointflow::io::detail
