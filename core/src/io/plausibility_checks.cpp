#include "plausibility_checks.hpp"

#include <cmath>

#include "interchange_columns.hpp"

namespace jointflow::io::detail {

namespace {

// The first column of the sensor whose check failed with `why` (first = base of the 6 columns of
// that sensor: gyro x,y,z then accel x,y,z), for the message.
std::size_t offending_column(const RawTable& t, std::size_t row, std::size_t first, RejectReason why,
                             const InputLimits& l) {
  const bool gyro = why == RejectReason::GyroNotFinite || why == RejectReason::GyroOverLimit;
  const std::size_t c0 = gyro ? first : first + 3;
  const double lim = gyro ? l.max_gyro_rad_s : l.max_acc_m_s2;
  for (std::size_t c = c0; c < c0 + 3; ++c) {
    const double v = t.col[c][row];
    if (!std::isfinite(v) || std::fabs(v) > lim) return c;
  }
  return c0;
}

}  // namespace

Status drop_implausible_rows(RawTable& t, const std::string& path, const CsvReadOptions& opt,
                             std::vector<std::string>& warnings, RejectCounts& rejected) {
  std::size_t kept = 0;
  for (std::size_t r = 0; r < t.rows; ++r) {
    const Vec3 gt(t.col[1][r], t.col[2][r], t.col[3][r]), at(t.col[4][r], t.col[5][r], t.col[6][r]);
    const Vec3 gs(t.col[7][r], t.col[8][r], t.col[9][r]), as(t.col[10][r], t.col[11][r], t.col[12][r]);
    RejectReason why{};
    bool ok = true;
    std::size_t first = 0;
    const InputLimits* lim = nullptr;
    if (!check_reading(gt, at, opt.limits_t, why)) {
      ok = false;
      first = 1;
      lim = &opt.limits_t;
      rejected.add(RejectCounts::T, why);
    } else if (!check_reading(gs, as, opt.limits_s, why)) {
      ok = false;
      first = 7;
      lim = &opt.limits_s;
      rejected.add(RejectCounts::S, why);
    }
    if (!ok) {
      const std::size_t c = offending_column(t, r, first, why, *lim);
      const bool gyro = c < first + 3;
      const double limit = gyro ? lim->max_gyro_rad_s : lim->max_acc_m_s2;
      warnings.push_back(where(path, t.line[r]) + ": field '" + t.name[c] + "': " +
                         num(t.col[c][r]) + (gyro ? " rad/s" : " m/s^2") + " (in SI) is beyond the " +
                         "plausibility limit +-" + num(limit) + (gyro ? " rad/s (--max-gyro)" : " m/s^2 (--max-acc)") +
                         ": row dropped (" + to_string(why) + ")");
      continue;
    }
    if (kept != r) {
      for (auto& col : t.col) col[kept] = col[r];
      if (t.has_ref) t.ref[kept] = t.ref[r];
      t.line[kept] = t.line[r];
    }
    ++kept;
  }
  if (kept == t.rows) return Status::ok();
  if (kept == 0)
    return Status::data(path + ": every row has a sensor value beyond the plausibility limits "
                               "(--max-gyro / --max-acc); nothing left to estimate from");
  for (auto& col : t.col) col.resize(kept);
  if (t.has_ref) t.ref.resize(kept);
  t.line.resize(kept);
  t.rows = kept;
  return Status::ok();
}

}  // namespace jointflow::io::detail
