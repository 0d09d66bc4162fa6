#pragma once
// AngleUncertainty: the 1-sigma of each fused angle (AngleOutput::sigma), from three parts the
// fusion can see in its own data. All are variances in rad^2; sigma = sqrt of their sum.
//
// 1. The complementary filter's error (slow: the part of the accelerometer angle's error that the
//    filter lets through, its low-pass). The filter's own variance P is computed with the paper's
//    R = 0.2 rad^2 (26 deg) and Q = 5e-6, which are weights, not noise figures: P sits at
//    (1.7-1.8 deg)^2 on rigid gait (RMSE 0.08 deg) and on wobbly gait (1.7-2.1 deg) alike. So the
//    variance is propagated here with the gain the filter actually used, K, and the noise it
//    actually sees: P <- (1-K)^2 P + K^2 R_eff. What passes a low-pass of gain K is K/2 times the
//    noise's spectrum near zero frequency, and the accelerometer angle's errors are far from
//    white: the 0.3 s mean makes neighbours share them, while wobble leaves 3-15 Hz residue with
//    almost nothing near zero. So R_eff is measured at low frequency, as an Allan variance: the
//    mean of the measurement (accelerometer minus gyro angle) over blocks of block_s, and
//    R_eff = (samples per block) x (difference of consecutive block means)^2 / 2, averaged over
//    the last blocks (tau_blocks of them). For white noise that is its variance. While few
//    blocks are in, R_eff is held at least at the gyro angle's own random walk (known from the
//    gyros' noise density, UncertaintyParams::gyro_noise_density), a floor that fades with the
//    blocks: on rigid gait that random walk is most of the filter's error.
// 2. The gyro angle's fast error (what the filter cannot correct: above its ~0.1 Hz corner). A
//    hinge's two segments share every angular velocity across the hinge axis; whatever they do
//    not share is rotation of a sensor on its segment (soft-tissue wobble) or an axis error. The
//    part across the axis is measured: both gyros in the joint plane, the thigh's turned by the
//    joint angle into the shank's plane coordinates, their difference integrated (leaky, tau_hp)
//    into a rotation angle and its running mean square taken (tau_var). The part about the axis,
//    which is what enters the angle, cannot be seen; it is taken as a fraction of the across part
//    (0.5 for the same wobble on every axis: two axes across the hinge, one about it; 0.35 as
//    calibrated, UncertaintyParams::about_axis_fraction).
// 3. The gyro angle's error from rotation off the hinge axis (turns). The relative rate is the
//    gyros projected on the fitted axes; a rotation both segments share (the walker turning: up
//    to 180 deg in 1.5 s) has no component along a perfect axis, but along an axis off by e it
//    leaks e x (rotation) into the gyro angle, a step the filter then removes with its own gain.
//    The shared rotation off the axis is measured (the mean of the two gyros' joint-plane
//    components, in shank-plane coordinates), integrated into an angle, and that integral decays
//    by (1 - K) at each filter correction, as the error it causes does; the variance is
//    axis_error_rad^2 x |integral|^2. On the simulator's rigid gait this is where the error's
//    tails were (docs/ACCURACY.md): excursions of 0.1-0.17 deg around turns, outside 2 sigma.
// What it does not cover: the constant offset of an uncalibrated angle (an arbitrary zero), the
// error of the zero itself, and wobble that is not the same about every axis.
#include <Eigen/Core>
#include <cstddef>

namespace jointflow {

struct UncertaintyParams {
  double tau_hp_s = 0.2;   // s, leak of the across-axis rotation integral (keeps 3-15 Hz wobble)
  double tau_var_s = 2.0;  // s, time constant of its running mean square
  // Variance about the axis / variance across it. Equal wobble on every axis gives 0.5; the
  // across-axis angle also holds gait-band mismatch from the axis error, which mostly does not
  // reach the angle. 0.35 is what the simulator calibrates to (docs/ACCURACY.md, seeds 1-4:
  // 1 deg wobble 68.4 % within 1 sigma). It was 0.2 while the refits under wobble kept axes
  // 3-11 deg off (FitterParams::refit_smoothing_s); with the better axes there is less mismatch
  // and 0.2 left 1 deg wobble at 62.4 / 92.1 % on the same seeds.
  double about_axis_fraction = 0.35;
  // s, block of the Allan variance of the filter's measurement: about the filter's time constant
  // (2-3 s), the scale whose errors pass it. Calibrated with about_axis_fraction (1 s: rigid gait
  // 38-45 % within 1 sigma, its slow error missed; 4 s: 77-93 %).
  double block_s = 3.0;
  double tau_blocks = 10.0;  // blocks, time constant of the Allan variance's running mean
  // rad, 1-sigma of the fitted axes' error that turns leak into the gyro angle (term 3): 0.001
  // (0.057 deg) is what the simulator calibrates to (seeds 1-4: rigid gait 94-99 % within 2 sigma
  // per seed instead of 90.2 % on seed 1; 0.002 puts 1 sigma at 73-83 %). 0 disables the term.
  double axis_error_rad = 0.001;
  // Floor of R_eff (term 1) while its Allan variance is young. On rigid gait the filter's error is
  // mostly the gyro angle's random walk (white gyro noise integrated), whose Allan variance at
  // blocks of n steps is q n^2 / 3, q = 2 N^2 dt per step (two gyros, density N per axis). It is
  // always in the measurement, so R_eff = max(R_data, q n^2 / 3 x exp(-pairs / tau_blocks)): the
  // floor is forgotten as old data are. Without it the first 8-20 s of a run rest on 2-6 block
  // pairs, and a low draw leaves the error outside 2 sigma (docs/ACCURACY.md).
  // rad/s/sqrt(Hz), the gyros' white noise density per axis, [0, 1]; 1e-3 is the simulator's
  // 0.01 rad/s per sample at 100 Hz (MEMS gyro datasheets give about 1e-4 to 3e-4; a density
  // above the sensor's makes sigma conservative in the first ~30 s only). 0 = no floor.
  double gyro_noise_density = 1e-3;
};

class AngleUncertainty {
 public:
  explicit AngleUncertainty(const UncertaintyParams& p = {}) : p_(p) {}

  // The filter (re)started at an estimate with this error variance (rad^2).
  void restart(double variance) { filter_var_ = variance; }
  // One filter correction with gain k (0..1) and measurement z (rad, accelerometer minus gyro
  // angle); dt in s since the previous sample.
  void correct(double k, double z, double dt);
  // The two gyros' joint-plane components (rad/s, each in its own plane basis) and the angle from
  // the thigh's plane coordinates to the shank's (rad); dt in s since the previous sample.
  void across_axis(const Eigen::Vector2d& g_t, const Eigen::Vector2d& g_s, double plane_angle, double dt);

  double measurement_variance() const { return r_eff_; }                       // rad^2, R_eff
  double filter_variance() const { return filter_var_; }                        // rad^2
  double fast_variance() const { return p_.about_axis_fraction * across_ms_; }  // rad^2
  double turn_variance() const {                                                // rad^2
    return p_.axis_error_rad * p_.axis_error_rad * turn_.squaredNorm();
  }
  double sigma() const;                                                         // rad

 private:
  UncertaintyParams p_;
  double filter_var_ = 0.0;
  double block_sum_ = 0.0;       // rad, sum of the measurements of the current block
  double block_time_ = 0.0;      // s, length of the current block so far
  std::size_t block_n_ = 0;      // measurements in it
  bool have_block_ = false;      // a previous block mean exists
  double prev_block_mean_ = 0.0; // rad
  double r_data_ = 0.0;          // rad^2, Allan variance times samples per block (running mean)
  double r_floor_ = 0.0;         // rad^2, the gyro random walk's R_eff at the current step
  double r_eff_ = 0.0;           // rad^2, R_eff: the data's, not below the fading floor
  double blocks_ = 0.0;          // block pairs seen (the mean is plain until tau_blocks)
  Eigen::Vector2d rot_ = Eigen::Vector2d::Zero();  // rad, leaky integral of the across-axis rate
  double across_ms_ = 0.0;                         // rad^2, running mean square of |rot_|
  Eigen::Vector2d turn_ = Eigen::Vector2d::Zero(); // rad, shared rotation off the axis, decaying with K
};

}  // namespace jointflow
