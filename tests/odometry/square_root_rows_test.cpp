// square_root_rows() (odometry/square_root_rows.hpp): the four rows keep
// what a Levenberg-Marquardt step reads of the rows they stand for, J^T J,
// J^T f and |f|^2, for a well-posed problem, for one with a singular J^T J
// (every constraint along one direction), and they are NaN for rows that
// are not finite.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>

#include "bfar/odometry/square_root_rows.hpp"

namespace bfar::odometry {
namespace {

using JacobianRows = Eigen::Matrix<double, Eigen::Dynamic, 3>;

CostModel::NormalEquations normal_equations_of(const JacobianRows& j, const Eigen::VectorXd& f) {
  CostModel::NormalEquations ne;
  ne.jtj = j.transpose() * j;
  ne.jtf = j.transpose() * f;
  ne.f2 = f.squaredNorm();
  return ne;
}

// f' and J' from square_root_rows(), and how far their three quantities are
// from `ne`'s, relative to the largest entry of each.
struct Compared {
  double jtj = 0.0, jtf = 0.0, f2 = 0.0;
};
Compared compare(const CostModel::NormalEquations& ne) {
  Eigen::Vector4d f;
  Eigen::Matrix<double, 4, 3> j;
  square_root_rows(ne, f.data(), j.data());
  Compared c;
  c.jtj = (j.transpose() * j - ne.jtj).cwiseAbs().maxCoeff() / ne.jtj.cwiseAbs().maxCoeff();
  c.jtf = (j.transpose() * f - ne.jtf).cwiseAbs().maxCoeff() /
          std::max(ne.jtf.cwiseAbs().maxCoeff(), 1e-300);
  c.f2 = std::abs(f.squaredNorm() - ne.f2) / ne.f2;
  EXPECT_EQ(j.row(3).cwiseAbs().maxCoeff(), 0.0);
  return c;
}

TEST(SquareRootRows, KeepTheNormalEquationsOfWellPosedRows) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    // Rows like registration's: unit translation columns, a rotation
    // column tens of metres long (ill-conditioned as theirs are).
    const int n = 20 + trial * 7;
    JacobianRows j(n, 3);
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i) {
      j(i, 0) = normal(rng);
      j(i, 1) = normal(rng);
      j(i, 2) = 60.0 * normal(rng);
      f[i] = 0.3 * normal(rng);
    }
    const Compared c = compare(normal_equations_of(j, f));
    EXPECT_LT(c.jtj, 1e-13) << trial;
    EXPECT_LT(c.jtf, 1e-12) << trial;
    EXPECT_LT(c.f2, 1e-13) << trial;
  }
}

TEST(SquareRootRows, KeepTheNormalEquationsWhenJtJIsSingular) {
  // Point-to-line rows whose normals are all (1, 0) and lever arms all 0:
  // only t_x is constrained, J^T J has rank 1 and no Cholesky factor.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = 40;
  JacobianRows j = JacobianRows::Zero(n, 3);
  Eigen::VectorXd f(n);
  for (int i = 0; i < n; ++i) {
    j(i, 0) = 1.0;
    f[i] = 0.2 + 0.05 * normal(rng);
  }
  const Compared c = compare(normal_equations_of(j, f));
  EXPECT_LT(c.jtj, 1e-14);
  EXPECT_LT(c.jtf, 1e-14);
  EXPECT_LT(c.f2, 1e-14);
}

TEST(SquareRootRows, KeepTheCostWhenJtJIsNearlySingular) {
  // Two columns equal to 1e-13 (a translation the rows barely tell from a
  // rotation): J^T J is singular up to the rounding of its entries, and its
  // Cholesky factor, when it has one, has a pivot of rounding size. The cost
  // must still be exact, and J^T J and the gradient along the
  // well-determined column kept.
  std::mt19937_64 rng(13);
  std::normal_distribution<double> normal(0.0, 1.0);
  int factored = 0;  // trials whose J^T J has a Cholesky factor
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 60;
    JacobianRows j(n, 3);
    Eigen::VectorXd f(n);
    for (int i = 0; i < n; ++i) {
      j(i, 0) = normal(rng);
      j(i, 1) = j(i, 0) * (1.0 + 1e-13 * normal(rng));
      j(i, 2) = 60.0 * normal(rng);
      f[i] = 0.2 + 0.05 * normal(rng);
    }
    const CostModel::NormalEquations ne = normal_equations_of(j, f);
    if (Eigen::LLT<Eigen::Matrix3d>(ne.jtj).info() == Eigen::Success) ++factored;
    Eigen::Vector4d rows;
    Eigen::Matrix<double, 4, 3> jacobian;
    square_root_rows(ne, rows.data(), jacobian.data());
    EXPECT_NEAR(rows.squaredNorm(), ne.f2, 1e-12 * ne.f2) << trial;
    EXPECT_LT((jacobian.transpose() * jacobian - ne.jtj).cwiseAbs().maxCoeff(),
              1e-12 * ne.jtj.cwiseAbs().maxCoeff())
        << trial;
    EXPECT_NEAR((jacobian.transpose() * rows)[2], ne.jtf[2], 1e-6 * ne.jtf.norm()) << trial;
  }
  EXPECT_GT(factored, 0) << "no trial took the Cholesky path";
}

TEST(SquareRootRows, AreNaNForRowsThatAreNotFinite) {
  JacobianRows j = JacobianRows::Identity(3, 3);
  Eigen::VectorXd f = Eigen::VectorXd::Ones(3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int what = 0; what < 3; ++what) {
    CostModel::NormalEquations ne = normal_equations_of(j, f);
    if (what == 0) ne.jtj(1, 2) = nan;
    if (what == 1) ne.jtf[0] = std::numeric_limits<double>::infinity();
    if (what == 2) ne.f2 = nan;
    Eigen::Vector4d rows;
    Eigen::Matrix<double, 4, 3> jacobian;
    square_root_rows(ne, rows.data(), jacobian.data());
    EXPECT_TRUE(std::isnan(rows.squaredNorm())) << what;
    EXPECT_TRUE(jacobian.array().isNaN().all()) << what;
    square_root_rows(ne, rows.data(), nullptr);  // the cost alone
    EXPECT_TRUE(std::isnan(rows.squaredNorm())) << what;
  }
}

}  // namespace
}  // namespace bfar::odometry
