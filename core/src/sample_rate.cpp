#include "jointflow/sample_rate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace jointflow {

double rate_from_timestamps(const double* t, std::size_t n) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = t[i] - t[i - 1];
    if (std::isfinite(d) && d > 0.0) dt.push_back(d);
  }
  if (dt.empty()) return kFallbackRateHz;
  std::sort(dt.begin(), dt.end());
  // Lower median for an even count: deterministic, and one of the measured intervals.
  const double med = dt[(dt.size() - 1) / 2];
  return std::clamp(1.0 / med, kMinRateHz, kMaxRateHz);
}

void RateProbe::push(double t) {
  if (done_) return;
  t_[n_++] = t;
  if (n_ == t_.size()) finish();
}

void RateProbe::finish() {
  if (done_) return;
  rate_ = rate_from_timestamps(t_.data(), n_);
  done_ = true;
}

int samples_for(double seconds, double rate_hz, int min_samples) {
  const double n = std::round(seconds * rate_hz);
  if (!(n >= min_samples)) return min_samples;
  return n > 1e9 ? 1000000000 : static_cast<int>(n);
}

}  // namespace jointflow
