#include "jointflow/angle_uncertainty.hpp"

#include <algorithm>
#include <cmath>

namespace jointflow {

void AngleUncertainty::across_axis(const Eigen::Vector2d& g_t, const Eigen::Vector2d& g_s, double plane_angle,
                                   double dt) {
  if (!(dt > 0.0)) return;
  dt = std::min(dt, 1.0);  // a gap counts as at most 1 s
  const double c = std::cos(plane_angle), s = std::sin(plane_angle);
  // The same physical vector has shank-plane coordinates Rot(plane_angle) * thigh-plane ones.
  const Eigen::Vector2d t_in_s(c * g_t.x() - s * g_t.y(), s * g_t.x() + c * g_t.y());
  rot_ = rot_ * std::exp(-dt / p_.tau_hp_s) + (g_s - t_in_s) * dt;
  turn_ += 0.5 * (g_s + t_in_s) * dt;  // what the segments share: the rotation of both (a turn)
  const double a = std::min(1.0, dt / p_.tau_var_s);
  across_ms_ += a * (rot_.squaredNorm() - across_ms_);
}

void AngleUncertainty::correct(double k, double z, double dt) {
  block_sum_ += z;
  ++block_n_;
  if (dt > 0.0) {
    block_time_ += std::min(dt, 1.0);
    // The random walk's Allan variance at blocks of n = block_s / dt steps: q n^2 / 3, with q the
    // gyro angle's variance per step (two gyros: 2 N^2 dt).
    const double step = std::min(dt, 1.0);
    const double n = p_.block_s / step;
    r_floor_ = 2.0 * p_.gyro_noise_density * p_.gyro_noise_density * step * n * n / 3.0;
  }
  if (block_time_ >= p_.block_s) {
    const double n = static_cast<double>(block_n_);
    const double mean = block_sum_ / n;
    if (have_block_) {
      const double diff = mean - prev_block_mean_;
      blocks_ += 1.0;
      const double a = std::max(1.0 / blocks_, 1.0 / p_.tau_blocks);
      r_data_ += a * (0.5 * n * diff * diff - r_data_);
    }
    have_block_ = true;
    prev_block_mean_ = mean;
    block_sum_ = 0.0;
    block_time_ = 0.0;
    block_n_ = 0;
  }
  // The gyro angle's random walk is always in the measurement, so R_eff is not taken below it;
  // the floor is forgotten as old data are, exp(-pairs / tau_blocks): it holds up a young Allan
  // variance (few block pairs, low by chance) and leaves the data alone later.
  r_eff_ = std::max(r_data_, r_floor_ * std::exp(-blocks_ / p_.tau_blocks));
  filter_var_ = (1.0 - k) * (1.0 - k) * filter_var_ + k * k * r_eff_;
  turn_ *= 1.0 - k;  // the filter removes this share of the gyro angle's error per correction
}

double AngleUncertainty::sigma() const {
  return std::sqrt(std::max(0.0, filter_var_) + fast_variance() + turn_variance());
}

}  // namespace jointflow
