#include "unit_checks.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow::io::detail {

namespace {

constexpr std::size_t kGyrT = 1, kAccT = 4, kGyrS = 7, kAccS = 10;  // first column of each triple
constexpr double kMaxPlausibleGyro = 35.0;                          // rad/s
constexpr double kGyroOutlierFraction = 0.01;
constexpr std::size_t kMinGyroOutliers = 3;
constexpr std::size_t kMinAccRows = 25;

double norm3(const RawTable& t, std::size_t c0, std::size_t r) {
  const double x = t.col[c0][r], y = t.col[c0 + 1][r], z = t.col[c0 + 2][r];
  return std::sqrt(x * x + y * y + z * z);
}

std::string triple(std::size_t c0) {
  return "fields '" + std::string(kColumnNames[c0]) + "', '" + std::string(kColumnNames[c0 + 1]) +
         "', '" + std::string(kColumnNames[c0 + 2]) + "'";
}

void scale_triple(RawTable& t, std::size_t c0, double k) {
  for (std::size_t c = c0; c < c0 + 3; ++c)
    for (double& v : t.col[c]) v *= k;
}

Status check_acc(const RawTable& t, const std::string& path, const CsvReadOptions& opt,
                 std::size_t c0) {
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
  const std::string at = where_range(path, t.line[0], t.line[n - 1]) + ": " + triple(c0) + ": ";
  if (opt.acc_unit == AccUnit::MeterPerSec2 && in_g > 1.0 / 20.0 && in_g < 1.0 / 5.0)
    return Status::data(at + "median |a| over the first second is " + num(med) +
                        " m/s^2, about 1 if read as g: the accelerometer looks like it is in g; "
                        "pass --acc-unit g (CsvReadOptions::acc_unit = AccUnit::G)");
  if (opt.acc_unit == AccUnit::G && in_g > 5.0 && in_g < 20.0)
    return Status::data(at + "median |a| over the first second is " + num(med / kStandardGravity) +
                        " g (" + num(med) +
                        " m/s^2): the accelerometer looks like it is in m/s^2 "
                        "already; pass --acc-unit m/s2 (CsvReadOptions::acc_unit = "
                        "AccUnit::MeterPerSec2)");
  return Status::ok();
}

Status check_gyro(const RawTable& t, const std::string& path, std::size_t c0) {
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
  if (count < kMinGyroOutliers || frac < kGyroOutlierFraction) return Status::ok();
  return Status::data(where(path, t.line[first]) + ": " + triple(c0) + ": |g| exceeds " +
                      num(kMaxPlausibleGyro) + " rad/s in " + std::to_string(count) + " rows (" +
                      num(100.0 * frac) + "%, peak " + num(peak) +
                      ", first at this line): the "
                      "gyroscope looks like it is in deg/s; pass --gyro-unit deg/s "
                      "(CsvReadOptions::gyro_unit = GyroUnit::DegPerSec)");
}

}  // namespace

void convert_to_si(RawTable& t, const CsvReadOptions& opt) {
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
  for (std::size_t c0 : {kAccT, kAccS})
    if (Status s = check_acc(t, path, opt, c0); !s) return s;
  if (opt.gyro_unit == GyroUnit::RadPerSec)
    for (std::size_t c0 : {kGyrT, kGyrS})
      if (Status s = check_gyro(t, path, c0); !s) return s;
  return Status::ok();
}

}  // namespace jointflow::io::detail
