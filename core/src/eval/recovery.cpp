// Moving RMS error and recovery time after events (see recovery.hpp).
#include "jointflow/eval/recovery.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow::eval {

std::vector<double> moving_rms(const std::vector<double>& t, const std::vector<double>& e,
                               double window_s) {
  const std::size_t n = std::min(t.size(), e.size());
  std::vector<double> out(n, kNaN);
  // Two-pointer sweep: [lo, k] are the samples with t > t(k) - window_s. The running sum is
  // recomputed from a prefix sum so it cannot drift over long recordings.
  std::vector<long double> prefix(n + 1, 0.0L);
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + static_cast<long double>(e[k]) * e[k];
  std::size_t lo = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (lo < k && !(t[lo] > t[k] - window_s)) ++lo;
    const long double ss = prefix[k + 1] - prefix[lo];
    const double mean_sq = static_cast<double>(ss / static_cast<long double>(k + 1 - lo));
    out[k] = std::sqrt(std::max(0.0, mean_sq));
  }
  return out;
}

std::vector<Recovery> recovery_times(const std::vector<double>& t,
                                     const std::vector<double>& moving_rms_deg,
                                     std::vector<double> events_s, double threshold_deg) {
  std::sort(events_s.begin(), events_s.end());
  const std::size_t n = std::min(t.size(), moving_rms_deg.size());
  std::vector<Recovery> out;
  for (std::size_t i = 0; i < events_s.size(); ++i) {
    Recovery r;
    r.event_t_s = events_s[i];
    const double span_end = (i + 1 < events_s.size()) ? events_s[i + 1]
                                                       : std::numeric_limits<double>::infinity();
    // Samples strictly inside (event, next event).
    std::size_t first = n, last = n;  // inclusive range [first, last]
    for (std::size_t k = 0; k < n; ++k) {
      if (t[k] <= r.event_t_s) continue;
      if (t[k] >= span_end) break;
      if (first == n) first = k;
      last = k;
    }
    if (first == n) {
      r.span_end_t_s = std::isfinite(span_end) ? span_end : r.event_t_s;
      out.push_back(r);
      continue;
    }
    r.span_end_t_s = std::isfinite(span_end) ? span_end : t[last];
    // Walk back from the end: the recovery starts right after the last sample at/above threshold
    // (a NaN counts as "not good").
    double peak = 0.0;
    std::size_t last_bad = n;  // n = none
    for (std::size_t k = first; k <= last; ++k) {
      const double v = moving_rms_deg[k];
      if (std::isfinite(v)) peak = std::max(peak, v);
      if (!(v < threshold_deg)) last_bad = k;
    }
    r.peak_rms_deg = peak;
    std::size_t rec = (last_bad == n) ? first : last_bad + 1;
    if (rec <= last) {
      r.recovered = true;
      r.recovered_t_s = t[rec];
      r.recovery_s = t[rec] - r.event_t_s;
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace jointflow::eval
