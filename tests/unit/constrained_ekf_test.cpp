// The information-form update equals the paper's literal N x N form.
#include <gtest/gtest.h>

#include <random>

#include "jointflow/constrained_ekf.hpp"

namespace jf = jointflow;

template <int P>
void check_equal(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixXd h(n, P);
  Eigen::VectorXd res(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < P; ++k) h(i, k) = nd(rng);
    res[i] = 0.1 * nd(rng);
  }
  jf::EkfState<P> prior;
  for (int k = 0; k < P; ++k) prior.x[k] = nd(rng);
  Eigen::Matrix<double, P, P> a;
  for (int r = 0; r < P; ++r)
    for (int c = 0; c < P; ++c) a(r, c) = 0.3 * nd(rng);
  prior.cov = a * a.transpose() + Eigen::Matrix<double, P, P>::Identity();
  jf::NormalEquations<P> ne;
  for (int i = 0; i < n; ++i) ne.add(h.row(i), -res[i]);
  const double q = 1e-3, r = 1e-3;
  const auto info = jf::information_update<P>(prior, ne, q, r);
  const auto lit = jf::literal_update<P, long double>(prior, h, res, q, r);
  const double dx = (info.x - lit.x).norm() / std::max(1.0, lit.x.norm());
  const double dp = (info.cov - lit.cov).norm() / lit.cov.norm();
  EXPECT_LT(dx, 1e-9) << "n=" << n;
  EXPECT_LT(dp, 1e-9) << "n=" << n;
}

TEST(ConstrainedEkf, InformationFormEqualsLiteralAxis) {
  for (unsigned s = 1; s <= 5; ++s) check_equal<4>(200, s);
}
TEST(ConstrainedEkf, InformationFormEqualsLiteralPosition) {
  for (unsigned s = 1; s <= 5; ++s) check_equal<6>(300, s);
}
// A linear problem e = H x - y: repeated updates of each form must reach the least-squares
// solution (here the exact truth, y having no noise). Both forms are checked on their own, so a
// bug shared by the two (which the equality tests above cannot see) still fails here.
struct LinearProblem {
  Eigen::MatrixXd h;
  Eigen::VectorXd y;
  Eigen::Vector4d truth{0.3, -0.2, 0.5, 1.0};
  LinearProblem() : h(100, 4) {
    std::mt19937 rng(7);
    std::normal_distribution<double> nd(0.0, 1.0);
    for (int i = 0; i < h.rows(); ++i)
      for (int k = 0; k < 4; ++k) h(i, k) = nd(rng);
    y = h * truth;
  }
  Eigen::VectorXd residual(const Eigen::Vector4d& x) const { return h * x - y; }
};

TEST(ConstrainedEkf, InformationFormConvergesToLeastSquares) {
  const LinearProblem lp;
  jf::EkfState<4> st{Eigen::Vector4d::Zero(), Eigen::Matrix4d::Identity()};
  for (int it = 0; it < 6; ++it) {
    const Eigen::VectorXd e = lp.residual(st.x);
    jf::NormalEquations<4> ne;
    for (int i = 0; i < lp.h.rows(); ++i) ne.add(lp.h.row(i), e[i]);
    st = jf::information_update<4>(st, ne, 1e-3, 1e-3);
  }
  EXPECT_LT((st.x - lp.truth).norm(), 1e-4);
}

TEST(ConstrainedEkf, LiteralFormConvergesToLeastSquares) {
  const LinearProblem lp;
  jf::EkfState<4> st{Eigen::Vector4d::Zero(), Eigen::Matrix4d::Identity()};
  const double start = lp.residual(st.x).norm();
  for (int it = 0; it < 6; ++it) st = jf::literal_update<4>(st, lp.h, -lp.residual(st.x), 1e-3, 1e-3);
  EXPECT_LT((st.x - lp.truth).norm(), 1e-4);
  EXPECT_LT(lp.residual(st.x).norm(), 1e-4 * start);
}
