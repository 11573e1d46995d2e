#include "bfar/odometry/square_root_rows.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bfar::odometry {
namespace {

using Matrix43 = Eigen::Matrix<double, 4, 3>;

// R (upper, R^T R = H) and b = R^-T g; false when H has no Cholesky factor.
bool cholesky_rows(const Eigen::Matrix3d& h, const Eigen::Vector3d& g, Eigen::Matrix3d& r,
                   Eigen::Vector3d& b) noexcept {
  const Eigen::LLT<Eigen::Matrix3d> llt(h);
  if (llt.info() != Eigen::Success) return false;
  r = llt.matrixU();
  b = llt.matrixL().solve(g);
  return r.allFinite() && b.allFinite();
}

// R = D^(1/2) V^T and b = D^(-1/2) V^T g on the eigenvalues that are not
// rounding (H positive semi-definite up to it).
void eigen_rows(const Eigen::Matrix3d& h, const Eigen::Vector3d& g, Eigen::Matrix3d& r,
                Eigen::Vector3d& b) noexcept {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(h);
  const Eigen::Vector3d lambda = eigen.eigenvalues();
  const Eigen::Matrix3d& v = eigen.eigenvectors();
  const double floor = 16.0 * std::numeric_limits<double>::epsilon() *
                       std::max(lambda.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  const Eigen::Vector3d vtg = v.transpose() * g;
  for (int i = 0; i < 3; ++i) {
    const double root = lambda[i] > floor ? std::sqrt(lambda[i]) : 0.0;
    r.row(i) = root * v.col(i).transpose();
    b[i] = root > 0.0 ? vtg[i] / root : 0.0;
  }
}

}  // namespace

void square_root_rows(const CostModel::NormalEquations& ne, double* f, double* jacobian) noexcept {
  Eigen::Map<Eigen::Vector4d> rows(f);
  if (!ne.jtj.allFinite() || !ne.jtf.allFinite() || !std::isfinite(ne.f2)) {
    rows.setConstant(std::numeric_limits<double>::quiet_NaN());
    if (jacobian != nullptr) Eigen::Map<Matrix43>(jacobian).setConstant(rows[0]);
    return;
  }
  Eigen::Matrix3d r;
  Eigen::Vector3d b;
  if (!cholesky_rows(ne.jtj, ne.jtf, r, b)) eigen_rows(ne.jtj, ne.jtf, r, b);
  // |b|^2 = g^T H^-1 g <= |f|^2 exactly; what rounding leaves above it is
  // taken off b, so that |f'|^2 is the cost in every case (J'^T f' then
  // differs from g by as little).
  const double b2 = b.squaredNorm();
  if (b2 > ne.f2) b *= std::sqrt(ne.f2 / b2);
  rows.head<3>() = b;
  rows[3] = std::sqrt(std::max(ne.f2 - b.squaredNorm(), 0.0));
  if (jacobian == nullptr) return;
  Eigen::Map<Matrix43> j(jacobian);
  j.topRows<3>() = r;
  j.row(3).setZero();
}

}  // namespace bfar::odometry
