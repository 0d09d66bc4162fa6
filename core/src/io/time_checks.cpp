#include "time_checks.hpp"

#include <algorithm>

namespace jointflow::io::detail {

double median_dt(const std::vector<double>& time) {
  if (time.size() < 2) return 0.0;
  std::vector<double> dt(time.size() - 1);
  for (std::size_t i = 1; i < time.size(); ++i) dt[i - 1] = time[i] - time[i - 1];
  auto mid = dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2);
  std::nth_element(dt.begin(), mid, dt.end());
  return *mid;
}

void report_time_gaps(const RawTable& t, const std::string& path,
                      std::vector<std::string>& warnings) {
  const std::vector<double>& time = t.col[0];
  const double med = median_dt(time);
  if (!(med > 0.0)) return;
  for (std::size_t i = 1; i < time.size(); ++i) {
    const double dt = time[i] - time[i - 1];
    if (dt <= kGapFactor * med) continue;
    warnings.push_back(where(path, t.line[i]) + ": field 't': time gap of " + num(dt) +
                       " s before this row (t " + num(time[i - 1]) + " -> " + num(time[i]) + ", " +
                       num(dt / med) + "x the median step " + num(med) +
                       " s); kept as is, the estimator integrates over the real dt");
  }
}

}  // namespace jointflow::io::detail
