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
  // With P- = L L^T:  P+ = (P-^-1 + A/r)^-1 = L (I + L^T A L / r)^-1 L^T. This never inverts P-
  // and keeps the symmetric positive definite structure, so it agrees with the literal form to
  // ~1e-12 rather than ~1e-9 when A/r dwarfs P-^-1.
  const Eigen::LLT<MatP> llt(p_pred);
  const MatP l = llt.matrixL();
  const MatP m = MatP::Identity() + l.transpose() * (ne.hth / r) * l;
  const Eigen::LLT<MatP> mllt(m);
  EkfState<P> post;
  post.cov = l * mllt.solve(l.transpose());
  post.cov = 0.5 * (post.cov + post.cov.transpose());
  post.x = prior.x + post.cov * (ne.htr / r);
  return post;
}

template <int P, typename Scalar>
EkfState<P> literal_update(const EkfState<P>& prior, const Eigen::MatrixXd& H_in,
                           const Eigen::VectorXd& res_in, double q, double r) {
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using MatP = Eigen::Matrix<Scalar, P, P>;
  const MatX H = H_in.cast<Scalar>();
  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> res = res_in.cast<Scalar>();
  const MatP p_pred = prior.cov.template cast<Scalar>() + Scalar(q) * MatP::Identity();
  MatX s = H * p_pred * H.transpose();
  s.diagonal().array() += Scalar(r);
  const MatX s_inv = s.inverse();  // the N x N inverse the paper writes
  const Eigen::Matrix<Scalar, P, Eigen::Dynamic> k = p_pred * H.transpose() * s_inv;
  EkfState<P> post;
  post.x = (prior.x.template cast<Scalar>() + k * res).template cast<double>();
  // (I - K H) P-, written in Joseph form (I-KH) P- (I-KH)^T + K R K^T: equal in exact arithmetic,
  // but the plain product cancels ~6 digits when H^T H / r dwarfs P-^-1.
  const MatP ikh = MatP::Identity() - k * H;
  post.cov = (ikh * p_pred * ikh.transpose() + Scalar(r) * k * k.transpose()).template cast<double>();
  return post;
}

}  // namespace jointflow
