#pragma once
// Fitting j and o on one window of samples with the constrained EKF (Algorithm 2), plus the
// excitation measures that decide whether the window says anything about them.
#include <vector>

#include "jointflow/gyro_derivative.hpp"
#include "jointflow/types.hpp"

namespace jointflow {

using SampleSpan = std::vector<const DerivedSample*>;

struct EkfConfig {
  // Weight (rad/s per m/s^2) of the accelerometer axial rows a~_T.j_T - a~_S.j_S added to the
  // axis fit (Olsson et al. 2020): both sensors see the same joint-centre acceleration, so its
  // component along the axis agrees. They make j observable where the gyro constraint is flat.
  // They need the relative sign settled and o known, so fit_axes uses them only when given
  // positions. 0 = the paper's gyro-only fit.
  double axial_weight = 0.0;
  int order = 6;     // iterations
  double q = 1e-3;   // Q = q I
  double r = 1e-3;   // R = r I
  double p0 = 1.0;   // P0 = p0 I
};

struct AxisFit {
  Vec3 j_t = Vec3::UnitZ();
  Vec3 j_s = Vec3::UnitZ();
  double rms = 0.0;           // rad/s, RMS of e_j at the solution
  double rms_gyro = 0.0;      // rad/s, RMS of |g| over both sensors (scale for rms)
  double min_info = 0.0;      // (rad/s)^2, smallest eigenvalue of H^T H / N at the solution
  Eigen::Matrix4d cov = Eigen::Matrix4d::Identity();  // posterior covariance of Psi_j
};

struct PositionFit {
  Vec3 o_t = Vec3::Zero();
  Vec3 o_s = Vec3::Zero();
  double rms = 0.0;           // m/s^2, RMS of e_o at the solution
  double min_info = 0.0;      // smallest eigenvalue of H^T H / N off the flat direction
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Identity();  // posterior of Psi_o
};

// Order iterations of Algorithm 2 for Psi_j = [phi_T theta_T phi_S theta_S] from (j_t0, j_s0).
// `prior_cov` is the covariance the filter starts from: P0 = p0 I when null (the paper), or the
// previous window's posterior when information is carried from window to window.
AxisFit fit_axes(const SampleSpan& w, const Vec3& j_t0, const Vec3& j_s0, const EkfConfig& c,
                 const Eigen::Matrix4d* prior_cov = nullptr, const Vec3* o_t = nullptr,
                 const Vec3* o_s = nullptr);
// RMS of e_j over the samples for the given axes.
double axis_rms(const SampleSpan& w, const Vec3& j_t, const Vec3& j_s);
// Multi-start over the sphere for the first fit: the best of `grid` x `grid` start pairs
// (hemisphere directions, since e_j ignores each axis' sign) plus the principal gyro axes.
AxisFit fit_axes_multistart(const SampleSpan& w, int grid, const EkfConfig& c);

// Order iterations of Algorithm 2 for Psi_o = [o_T o_S] from (o_t0, o_s0), then the shift along
// the flat direction to the point of the axis closest to the sensors (Seel et al. 2014).
PositionFit fit_positions(const SampleSpan& w, const Vec3& o_t0, const Vec3& o_s0,
                          const Vec3& j_t, const Vec3& j_s, const EkfConfig& c,
                          const Eigen::Matrix<double, 6, 6>* prior_cov = nullptr);
// Removes the flat direction (o_T + l j_T, o_S + l j_S) of e_o: l = -(o_T.j_T + o_S.j_S) / 2.
void shift_along_axis(Vec3& o_t, Vec3& o_s, const Vec3& j_t, const Vec3& j_s);

// Replaces gyros, accelerometers and gyro derivatives of each sample by their mean over the
// samples within +-half_width_s (truncated at the ends of the vector), and sets sgyr_* to the
// smoothed gyros. Used on the fitter's private copy of a span. half_width_s <= 0: sgyr_* = gyr.
void smooth_samples(std::vector<DerivedSample>& d, double half_width_s);

// RMS of |g| of each sensor over the samples, rad/s.
void gyro_rms(const SampleSpan& w, double* rms_t, double* rms_s);

// Hemisphere directions used by the multi-start (deterministic Fibonacci lattice).
std::vector<Vec3> hemisphere_directions(int n);

}  // namespace jointflow
