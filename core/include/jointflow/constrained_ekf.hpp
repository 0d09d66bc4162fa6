#pragma once
// The constrained EKF of the paper's Algorithm 2 (after Walker 2006): a state x of p parameters,
// a pseudo-measurement z = 0 per sample with residual r = -e(x) stacked over the window (N rows),
// F = I, Q = q I, R = r I_N, repeated `order` times on the same window.
//
// With R = r I the N x N innovation inverse of the literal form is avoidable:
//   P+ = (P-^{-1} + H^T H / r)^{-1},   x+ = x + P+ H^T res / r
// (docs/METHOD.md trap 7). information_update() is that p x p form; literal_update() is the paper's
// N x N form, kept as the reference the tests compare against.
#include <Eigen/Core>

namespace jointflow {

template <int P>
struct EkfState {
  Eigen::Matrix<double, P, 1> x;
  Eigen::Matrix<double, P, P> cov;
};

// Normal equations accumulated over the window: A = H^T H, b = H^T res, with res = -e.
template <int P>
struct NormalEquations {
  Eigen::Matrix<double, P, P> hth = Eigen::Matrix<double, P, P>::Zero();
  Eigen::Matrix<double, P, 1> htr = Eigen::Matrix<double, P, 1>::Zero();
  double sum_sq = 0.0;  // sum of e^2
  int rows = 0;
  void add(const Eigen::Matrix<double, 1, P>& h, double e) {
    hth.noalias() += h.transpose() * h;
    htr.noalias() -= h.transpose() * e;
    sum_sq += e * e;
    ++rows;
  }
};

// Predict (P += q I) then correct in information form. Returns the updated state.
template <int P>
EkfState<P> information_update(const EkfState<P>& prior, const NormalEquations<P>& ne, double q,
                               double r);

// The literal Algorithm 2 correction with the N x N innovation matrix, for testing and the
// benchmark. H is N x P, res = -e (N). `Scalar` is the arithmetic the N x N algebra is done in:
// the tests run it in long double to have a reference more accurate than the form under test.
template <int P, typename Scalar = double>
EkfState<P> literal_update(const EkfState<P>& prior, const Eigen::MatrixXd& H,
                           const Eigen::VectorXd& res, double q, double r);

}  // namespace jointflow

#include "jointflow/constrained_ekf_impl.hpp"
