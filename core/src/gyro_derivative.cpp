#include "jointflow/gyro_derivative.hpp"

#include <algorithm>

namespace jointflow {

Vec3 five_point_derivative(const Vec3& gm2, const Vec3& gm1, const Vec3& gp1, const Vec3& gp2,
                           double tm2, double tp2) {
  const double h = (tp2 - tm2) / 4.0;
  return (gm2 - 8.0 * gm1 + 8.0 * gp1 - gp2) / (12.0 * h);
}

namespace {
Vec3 two_point(const Vec3& a, const Vec3& b, double ta, double tb) { return (b - a) / (tb - ta); }
}  // namespace

// Sample k given the samples held in the ring (at most k-2 .. k+2 are needed).
DerivedSample DerivativeDelayLine::make(std::uint64_t k) const {
  DerivedSample d;
  d.index = k;
  d.pair = at(k);
  const std::uint64_t n = pushed_;  // samples known so far: 0 .. n-1
  const bool has_m2 = k >= 2, has_p2 = k + 2 < n;
  const bool has_m1 = k >= 1, has_p1 = k + 1 < n;
  if (has_m2 && has_p2) {
    const auto &m2 = at(k - 2), &m1 = at(k - 1), &p1 = at(k + 1), &p2 = at(k + 2);
    d.dgyr_t = five_point_derivative(m2.gyr_t, m1.gyr_t, p1.gyr_t, p2.gyr_t, m2.t, p2.t);
    d.dgyr_s = five_point_derivative(m2.gyr_s, m1.gyr_s, p1.gyr_s, p2.gyr_s, m2.t, p2.t);
  } else if (has_m1 && has_p1) {  // 3-point central
    const auto &m1 = at(k - 1), &p1 = at(k + 1);
    d.dgyr_t = two_point(m1.gyr_t, p1.gyr_t, m1.t, p1.t);
    d.dgyr_s = two_point(m1.gyr_s, p1.gyr_s, m1.t, p1.t);
  } else if (has_p1) {  // forward (first sample)
    const auto& p1 = at(k + 1);
    d.dgyr_t = two_point(d.pair.gyr_t, p1.gyr_t, d.pair.t, p1.t);
    d.dgyr_s = two_point(d.pair.gyr_s, p1.gyr_s, d.pair.t, p1.t);
  } else if (has_m1) {  // backward (last sample)
    const auto& m1 = at(k - 1);
    d.dgyr_t = two_point(m1.gyr_t, d.pair.gyr_t, m1.t, d.pair.t);
    d.dgyr_s = two_point(m1.gyr_s, d.pair.gyr_s, m1.t, d.pair.t);
  }  // a single-sample stream has zero derivative
  const std::uint64_t lo = k >= 2 ? k - 2 : 0, hi = std::min<std::uint64_t>(k + 2, n - 1);
  Vec3 st = Vec3::Zero(), ss = Vec3::Zero();
  for (std::uint64_t i = lo; i <= hi; ++i) {
    st += at(i).gyr_t;
    ss += at(i).gyr_s;
  }
  const double m = static_cast<double>(hi - lo + 1);
  d.sgyr_t = st / m;
  d.sgyr_s = ss / m;
  return d;
}

std::optional<DerivedSample> DerivativeDelayLine::push(const ImuPairSample& sample) {
  ring_[pushed_ % ring_.size()] = sample;
  ++pushed_;
  if (pushed_ < 3) return std::nullopt;  // sample k-2 needs k+2 .. emitted when k+2 arrives
  const std::uint64_t k = pushed_ - 3;   // newest is k+2
  emitted_ = k + 1;
  return make(k);
}

std::vector<DerivedSample> DerivativeDelayLine::finish() {
  std::vector<DerivedSample> out;
  while (emitted_ < pushed_) out.push_back(make(emitted_++));
  return out;
}

}  // namespace jointflow
