#pragma once
// Template definitions for constrained_ekf.hpp (p is 4 or 6, fixed at compile time).
#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace jointflow {

template <int P>
EkfState<P> information_update(const EkfState<P>& prior, const NormalEquations<P>& ne, double q,
                               double r) {
  using MatP = Eigen::Matrix<double, P, P>;
  const MatP p_pred = prior.cov + q * MatP::Identity();
  // Information of the prediction plus the window's information.
  const MatP info = p_pred.inverse() + ne.hth / r;
  EkfState<P> post;
  Eigen::LDLT<MatP> ldlt(info);
  post.cov = ldlt.solve(MatP::Identity());
  post.cov = 0.5 * (post.cov + post.cov.transpose());
  post.x = prior.x + ldlt.solve(ne.htr / r);
  return post;
}

template <int P>
EkfState<P> literal_update(const EkfState<P>& prior, const Eigen::MatrixXd& H,
                           const Eigen::VectorXd& res, double q, double r) {
  using MatP = Eigen::Matrix<double, P, P>;
  const MatP p_pred = prior.cov + q * MatP::Identity();
  const Eigen::Index n = H.rows();
  Eigen::MatrixXd s = H * p_pred * H.transpose();
  s.diagonal().array() += r;
  const Eigen::MatrixXd s_inv = s.inverse();  // the N x N inverse the paper writes
  const Eigen::Matrix<double, P, Eigen::Dynamic> k = p_pred * H.transpose() * s_inv;
  EkfState<P> post;
  post.x = prior.x + k * res;
  post.cov = (MatP::Identity() - k * H) * p_pred;
  (void)n;
  return post;
}

}  // namespace jointflow
