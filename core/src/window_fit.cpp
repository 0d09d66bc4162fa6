#include "jointflow/window_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "jointflow/axis_model.hpp"
#include "jointflow/constrained_ekf.hpp"
#include "jointflow/position_model.hpp"
#include "jointflow/spherical.hpp"

namespace jointflow {
namespace {

// Normal equations of e_j at psi, from the tested rows of axis_model.hpp. The spherical
// Jacobians are evaluated once per iteration (AxisPairLinearization), not per row.
NormalEquations<4> axis_normal_equations(const SampleSpan& w, const Eigen::Vector4d& psi,
                                         double axial_weight = 0.0, const Vec3* o_t = nullptr,
                                         const Vec3* o_s = nullptr) {
  const AxisPairLinearization axes = AxisPairLinearization::at(psi);
  NormalEquations<4> ne;
  Eigen::RowVector4d h;
  for (const DerivedSample* d : w) {
    const double e = axis_residual_and_jacobian(d->sgyr_t, d->sgyr_s, axes, &h);
    ne.add(h, e);
  }
  if (axial_weight > 0.0 && o_t && o_s) {
    // Axial rows are kept out of sum_sq/rows so the reported cost stays the paper's e_j.
    const double sum_sq = ne.sum_sq;
    const int rows = ne.rows;
    for (const DerivedSample* d : w) {
      const Vec3 at = joint_centre_acceleration(d->pair.acc_t, d->pair.gyr_t, d->dgyr_t, *o_t);
      const Vec3 as = joint_centre_acceleration(d->pair.acc_s, d->pair.gyr_s, d->dgyr_s, *o_s);
      const double e = axial_residual_and_jacobian(at, as, axial_weight, axes, &h);
      ne.add(h, e);
    }
    ne.sum_sq = sum_sq;
    ne.rows = rows;
  }
  return ne;
}

double smallest_eigenvalue(const Eigen::Matrix4d& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(m, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

Eigen::Vector4d psi_from_axes(const Vec3& j_t, const Vec3& j_s) {
  const SphericalAngles a = spherical_from_axis(j_t), b = spherical_from_axis(j_s);
  return {a.phi, a.theta, b.phi, b.theta};
}

}  // namespace

double axis_rms(const SampleSpan& w, const Vec3& j_t, const Vec3& j_s) {
  if (w.empty()) return 0.0;
  double sum_sq = 0.0;
  for (const DerivedSample* d : w) {
    const double e = axis_residual(d->sgyr_t, d->sgyr_s, j_t, j_s);
    sum_sq += e * e;
  }
  return std::sqrt(sum_sq / static_cast<double>(w.size()));
}

void smooth_samples(std::vector<DerivedSample>& d, double half_width_s) {
  const std::size_t n = d.size();
  if (n == 0) return;
  int l = 0;
  if (half_width_s > 0.0 && n > 1) {
    const double dt = (d.back().pair.t - d.front().pair.t) / static_cast<double>(n - 1);
    if (dt > 0.0) l = static_cast<int>(std::lround(half_width_s / dt));
  }
  if (l <= 0) {
    for (DerivedSample& x : d) {
      x.sgyr_t = x.pair.gyr_t;
      x.sgyr_s = x.pair.gyr_s;
    }
    return;
  }
  // Prefix sums make the running mean O(n) whatever the width. Six signals: both gyros, both
  // accelerometers and both gyro derivatives, so the joint-centre model stays consistent.
  using Six = Eigen::Matrix<double, 18, 1>;
  std::vector<Six> c(n + 1, Six::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    Six v;
    v << d[i].pair.gyr_t, d[i].pair.gyr_s, d[i].pair.acc_t, d[i].pair.acc_s, d[i].dgyr_t, d[i].dgyr_s;
    c[i + 1] = c[i] + v;
  }
  const std::size_t ul = static_cast<std::size_t>(l);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= ul ? i - ul : 0, hi = std::min(n - 1, i + ul);
    const Six m = (c[hi + 1] - c[lo]) / static_cast<double>(hi - lo + 1);
    d[i].sgyr_t = m.segment<3>(0);
    d[i].sgyr_s = m.segment<3>(3);
    d[i].pair.acc_t = m.segment<3>(6);
    d[i].pair.acc_s = m.segment<3>(9);
    d[i].dgyr_t = m.segment<3>(12);
    d[i].dgyr_s = m.segment<3>(15);
    d[i].pair.gyr_t = d[i].sgyr_t;
    d[i].pair.gyr_s = d[i].sgyr_s;
  }
}

void gyro_rms(const SampleSpan& w, double* rms_t, double* rms_s) {
  double st = 0.0, ss = 0.0;
  for (const DerivedSample* d : w) {
    st += d->pair.gyr_t.squaredNorm();
    ss += d->pair.gyr_s.squaredNorm();
  }
  const double n = std::max<double>(1.0, static_cast<double>(w.size()));
  *rms_t = std::sqrt(st / n);
  *rms_s = std::sqrt(ss / n);
}

AxisFit fit_axes(const SampleSpan& w, const Vec3& j_t0, const Vec3& j_s0, const EkfConfig& c,
                 const Eigen::Matrix4d* prior_cov, const Vec3* o_t, const Vec3* o_s) {
  EkfState<4> st;
  st.x = psi_from_axes(j_t0, j_s0);
  st.cov = prior_cov ? *prior_cov : Eigen::Matrix4d(c.p0 * Eigen::Matrix4d::Identity());
  for (int it = 0; it < c.order; ++it) {
    const NormalEquations<4> ne = axis_normal_equations(w, st.x, c.axial_weight, o_t, o_s);
    st = information_update(st, ne, c.q, c.r);
  }
  AxisFit f;
  f.j_t = axis_from_spherical(st.x[0], st.x[1]);
  f.j_s = axis_from_spherical(st.x[2], st.x[3]);
  f.cov = st.cov;
  // Excitation: information of all rows used (gyro and, when given, axial), per gyro row.
  const NormalEquations<4> ne = axis_normal_equations(w, st.x, c.axial_weight, o_t, o_s);
  const double n = std::max(1, ne.rows);
  f.rms = std::sqrt(ne.sum_sq / n);
  f.min_info = smallest_eigenvalue(ne.hth / n);
  double rt = 0.0, rs = 0.0;
  gyro_rms(w, &rt, &rs);
  f.rms_gyro = std::sqrt(0.5 * (rt * rt + rs * rs));
  return f;
}

std::vector<Vec3> hemisphere_directions(int n) {
  // Fibonacci lattice on the upper hemisphere (z >= 0); tilted slightly so no point sits on the
  // spherical chart's poles.
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(n));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n;  // (0, 1]
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    Vec3 v(r * std::cos(phi), r * std::sin(phi), z);
    v = Eigen::AngleAxisd(0.1, Vec3(1, 1, 0).normalized()) * v;
    out.push_back(v.normalized());
  }
  return out;
}

namespace {
// Principal axis of a sensor's angular velocity: for hinge-dominated motion, close to j.
Vec3 principal_gyro_axis(const SampleSpan& w, bool proximal) {
  Mat3 c = Mat3::Zero();
  for (const DerivedSample* d : w) {
    const Vec3& g = proximal ? d->sgyr_t : d->sgyr_s;
    c.noalias() += g * g.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> es(c);
  return es.eigenvectors().col(2);
}
}  // namespace

AxisFit fit_axes_multistart(const SampleSpan& w, int grid, const EkfConfig& c) {
  // Screen the starts on a subsample (cheap), then refine the best few on the whole window.
  SampleSpan sub;
  const std::size_t stride = std::max<std::size_t>(1, w.size() / 60);
  for (std::size_t i = 0; i < w.size(); i += stride) sub.push_back(w[i]);
  std::vector<std::pair<Vec3, Vec3>> starts;
  starts.emplace_back(principal_gyro_axis(w, true), principal_gyro_axis(w, false));
  const std::vector<Vec3> dirs = hemisphere_directions(grid);
  for (const Vec3& a : dirs)
    for (const Vec3& b : dirs) starts.emplace_back(a, b);
  EkfConfig screen = c;
  screen.order = 5;
  std::vector<std::pair<double, AxisFit>> screened;
  screened.reserve(starts.size());
  for (const auto& start : starts) {
    AxisFit f = fit_axes(sub, start.first, start.second, screen);
    screened.emplace_back(f.rms, f);
  }
  std::sort(screened.begin(), screened.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  AxisFit best;
  double best_rms = std::numeric_limits<double>::infinity();
  EkfConfig refine = c;
  refine.order = std::max(c.order, 8);
  for (std::size_t i = 0; i < std::min<std::size_t>(4, screened.size()); ++i) {
    AxisFit f = fit_axes(w, screened[i].second.j_t, screened[i].second.j_s, refine);
    if (f.rms < best_rms) {
      best_rms = f.rms;
      best = f;
    }
  }
  return best;
}

void shift_along_axis(Vec3& o_t, Vec3& o_s, const Vec3& j_t, const Vec3& j_s) {
  const double l = -(o_t.dot(j_t) + o_s.dot(j_s)) / 2.0;
  o_t += l * j_t;
  o_s += l * j_s;
}

namespace {
NormalEquations<6> position_normal_equations(const SampleSpan& w, const Vec3& o_t,
                                             const Vec3& o_s) {
  NormalEquations<6> ne;
  Eigen::Matrix<double, 1, 6> h;
  for (const DerivedSample* d : w) {
    const double e = position_residual_and_jacobian(d->pair.acc_t, d->pair.gyr_t, d->dgyr_t, o_t,
                                                    d->pair.acc_s, d->pair.gyr_s, d->dgyr_s, o_s, &h);
    ne.add(h, e);
  }
  return ne;
}
}  // namespace

PositionFit fit_positions(const SampleSpan& w, const Vec3& o_t0, const Vec3& o_s0,
                          const Vec3& j_t, const Vec3& j_s, const EkfConfig& c,
                          const Eigen::Matrix<double, 6, 6>* prior_cov) {
  EkfState<6> st;
  st.x << o_t0, o_s0;
  st.cov = prior_cov ? *prior_cov
                     : Eigen::Matrix<double, 6, 6>(c.p0 * Eigen::Matrix<double, 6, 6>::Identity());
  for (int it = 0; it < c.order; ++it) {
    const NormalEquations<6> ne = position_normal_equations(w, st.x.head<3>(), st.x.tail<3>());
    st = information_update(st, ne, c.q, c.r);
  }
  PositionFit f;
  f.o_t = st.x.head<3>();
  f.o_s = st.x.tail<3>();
  f.cov = st.cov;
  shift_along_axis(f.o_t, f.o_s, j_t, j_s);
  const NormalEquations<6> ne = position_normal_equations(w, f.o_t, f.o_s);
  const double n = std::max(1, ne.rows);
  f.rms = std::sqrt(ne.sum_sq / n);
  // Information off the flat direction d = [j_T; j_S]/sqrt(2): project it out.
  Eigen::Matrix<double, 6, 1> dflat;
  dflat << j_t, j_s;
  dflat.normalize();
  const Eigen::Matrix<double, 6, 6> proj =
      Eigen::Matrix<double, 6, 6>::Identity() - dflat * dflat.transpose();
  const Eigen::Matrix<double, 6, 6> a = proj * (ne.hth / n) * proj;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(a, Eigen::EigenvaluesOnly);
  f.min_info = es.eigenvalues()[1];  // [0] is the (projected-out) flat direction
  return f;
}

}  // namespace jointflow
