// Alignment of an estimate onto a reference's time base (see series.hpp).
#include "jointflow/eval/series.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow::eval {

double interpolate_at(const Series& ref, double t, const AlignOptions& opt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = std::min(ref.t.size(), ref.v.size());
  if (n == 0 || !std::isfinite(t)) return nan;
  if (t < ref.t.front() - opt.edge_tolerance_s || t > ref.t[n - 1] + opt.edge_tolerance_s) return nan;
  if (t <= ref.t.front()) return ref.v.front();
  if (t >= ref.t[n - 1]) return ref.v[n - 1];
  // First sample with time > t; its predecessor has time <= t.
  const auto end = ref.t.begin() + static_cast<std::ptrdiff_t>(n);
  const std::size_t hi = static_cast<std::size_t>(std::upper_bound(ref.t.begin(), end, t) - ref.t.begin());
  const std::size_t lo = hi - 1;
  if (ref.t[lo] == t) return ref.v[lo];  // exact hit: no interpolation, NaN neighbours irrelevant
  const double t0 = ref.t[lo], t1 = ref.t[hi], v0 = ref.v[lo], v1 = ref.v[hi];
  if (!std::isfinite(v0) || !std::isfinite(v1)) return nan;
  if (t1 - t0 > opt.max_ref_gap_s) return nan;
  const double w = (t - t0) / (t1 - t0);
  return v0 + w * (v1 - v0);
}

AlignedPair align_by_time(const Series& est, const Series& ref, const AlignOptions& opt) {
  AlignedPair out;
  const std::size_t n = std::min(est.t.size(), est.v.size());
  out.t.reserve(n);
  out.est.reserve(n);
  out.ref.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(est.v[k]) || !std::isfinite(est.t[k])) continue;
    const double r = interpolate_at(ref, est.t[k], opt);
    if (!std::isfinite(r)) continue;
    out.t.push_back(est.t[k]);
    out.est.push_back(est.v[k]);
    out.ref.push_back(r);
  }
  return out;
}

AlignedPair drop_before(const AlignedPair& p, double t_start_s) {
  AlignedPair out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.t[k] < t_start_s) continue;
    out.t.push_back(p.t[k]);
    out.est.push_back(p.est[k]);
    out.ref.push_back(p.ref[k]);
  }
  return out;
}

}  // namespace jointflow::eval
