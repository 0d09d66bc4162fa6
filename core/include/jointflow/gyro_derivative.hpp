#pragma once
// Angular acceleration g_dot from gyro samples, and the two-sample look-ahead it needs.
//
// Interior samples use the symmetric 5-point stencil of Seel et al. (2014):
//   g_dot(k) = (g(k-2) - 8 g(k-1) + 8 g(k+1) - g(k+2)) / (12 h),  h = (t(k+2) - t(k-2)) / 4.
// The first two and the last two samples of a stream use lower-order stencils (forward / central
// 3-point / backward), so every sample gets a derivative and the stream's ends are defined exactly
// the same way in the offline tool and in the services.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "jointflow/types.hpp"

namespace jointflow {

Vec3 five_point_derivative(const Vec3& gm2, const Vec3& gm1, const Vec3& gp1, const Vec3& gp2,
                           double tm2, double tp2);

// A paired sample with the derivatives of both gyros attached.
struct DerivedSample {
  std::uint64_t index = 0;  // 0-based position in the stream
  ImuPairSample pair;       // the reading of both sensors it was derived from
  Vec3 dgyr_t = Vec3::Zero();  // rad/s^2
  Vec3 dgyr_s = Vec3::Zero();  // rad/s^2
  // Centred 5-sample mean of each gyro (same look-ahead as the derivative; fewer samples at the
  // stream's ends). The axis fit uses it: soft-tissue wobble puts most of its angular velocity
  // above the gait band, and |g x j| of a noisy g is biased upwards.
  Vec3 sgyr_t = Vec3::Zero();  // rad/s
  Vec3 sgyr_s = Vec3::Zero();  // rad/s
};

// Delays a stream by two samples and attaches g_dot.
class DerivativeDelayLine {
 public:
  // Push sample k. Returns sample k-2 with its derivatives (k-1 and k-2 at the first pushes).
  std::optional<DerivedSample> push(const ImuPairSample& sample);
  // End of stream: the (at most two) samples still held, with one-sided derivatives.
  std::vector<DerivedSample> finish();
  std::uint64_t pushed() const { return pushed_; }

 private:
  DerivedSample make(std::uint64_t k) const;
  const ImuPairSample& at(std::uint64_t k) const { return ring_[k % ring_.size()]; }
  std::array<ImuPairSample, 5> ring_{};
  std::uint64_t pushed_ = 0;   // samples received
  std::uint64_t emitted_ = 0;  // samples returned
};

}  // namespace jointflow
