// Registration residuals as Ceres cost functions, analytic Jacobians
// (checked against numeric differentiation with ceres::GradientChecker in
// tests/odometry/costs_test.cpp).
//
// One parameter block of size 3: the pose x = (t_x, t_y, theta) of the scan
// in the world frame, T_{world<-scan}, with R = R(theta). A source surface
// point has mean p (scan frame); its target in a keyframe has mean q,
// normal n and square-root information U (all in the world frame). With
//   d = R p + t - q,   dR p / dtheta = (-s p_x - c p_y, c p_x - s p_y)
// (c = cos theta, s = sin theta):
//
//   P2L  r = n^T d                      J = [n_x, n_y, n^T dRp/dtheta]      (1 x 3)
//   P2P  r = d                          J = [I_2 | dRp/dtheta]              (2 x 3)
//   P2D  r = U d, U^T U = Sigma_q^-1    J = U [I_2 | dRp/dtheta]            (2 x 3)
//
// so |r|^2 is the squared point-to-line distance, the squared Euclidean
// distance, and the Mahalanobis distance d^T Sigma_q^-1 d respectively (for
// P2D only because U is the UPPER factor; see surface_points.hpp).
//
// Ownership: Create() returns a new object the caller (or a ceres::Problem
// that takes ownership) deletes. The objects are mutable through set() so a
// registration can keep a pool of them across scans instead of allocating
// one per residual. Threads: Evaluate() is const and thread-safe.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>
#include <cmath>

namespace bfar::odometry {

// The arithmetic of the three residuals, shared by the cost classes below
// and by the registration's one function over all correspondences
// (cost_model.hpp), so both compute the same bits. J is row-major, 3
// columns; j may be null (residual only).

/// cos and sin of the pose angle x[2], computed once per evaluation.
struct PoseRotation {
  double c = 1.0;
  double s = 0.0;
  explicit PoseRotation(double theta) noexcept : c(std::cos(theta)), s(std::sin(theta)) {}
};

/// d = R p + t - q and dRp/dtheta.
struct Offset {
  Eigen::Vector2d d;
  Eigen::Vector2d d_theta;
};

inline Offset offset(const double* x, const PoseRotation& rot, const Eigen::Vector2d& p,
                     const Eigen::Vector2d& q) noexcept {
  const double c = rot.c, s = rot.s;
  return {Eigen::Vector2d(c * p.x() - s * p.y() + x[0] - q.x(), s * p.x() + c * p.y() + x[1] - q.y()),
          Eigen::Vector2d(-s * p.x() - c * p.y(), c * p.x() - s * p.y())};
}

/// P2L: r = n^T d, J = [n_x, n_y, n^T dRp/dtheta].
inline void point_to_line(const Offset& o, const Eigen::Vector2d& n, double* r,
                          double* j) noexcept {
  r[0] = n.dot(o.d);
  if (j == nullptr) return;
  j[0] = n.x();
  j[1] = n.y();
  j[2] = n.dot(o.d_theta);
}

/// P2P: r = d, J = [I_2 | dRp/dtheta].
inline void point_to_point(const Offset& o, double* r, double* j) noexcept {
  r[0] = o.d.x();
  r[1] = o.d.y();
  if (j == nullptr) return;
  j[0] = 1.0;
  j[1] = 0.0;
  j[2] = o.d_theta.x();
  j[3] = 0.0;
  j[4] = 1.0;
  j[5] = o.d_theta.y();
}

/// P2D: r = U d, J = U [I_2 | dRp/dtheta].
inline void point_to_distribution(const Offset& o, const Eigen::Matrix2d& u, double* r,
                                  double* j) noexcept {
  const Eigen::Vector2d ud = u * o.d;
  r[0] = ud.x();
  r[1] = ud.y();
  if (j == nullptr) return;
  const Eigen::Vector2d j_theta = u * o.d_theta;
  j[0] = u(0, 0);
  j[1] = u(0, 1);
  j[2] = j_theta.x();
  j[3] = u(1, 0);
  j[4] = u(1, 1);
  j[5] = j_theta.y();
}

/// P2L: r = n^T (R p + t - q).
class PointToLineCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  PointToLineCost() = default;
  PointToLineCost(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& n)
      : p_(p), q_(q), n_(n) {}
  static PointToLineCost* Create(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                 const Eigen::Vector2d& n) {
    return new PointToLineCost(p, q, n);
  }
  void set(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& n) noexcept {
    p_ = p;
    q_ = q;
    n_ = n;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero(), q_ = Eigen::Vector2d::Zero(),
                  n_ = Eigen::Vector2d::UnitX();
};

/// P2P: r = R p + t - q.
class PointToPointCost final : public ceres::SizedCostFunction<2, 3> {
 public:
  PointToPointCost() = default;
  PointToPointCost(const Eigen::Vector2d& p, const Eigen::Vector2d& q) : p_(p), q_(q) {}
  static PointToPointCost* Create(const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    return new PointToPointCost(p, q);
  }
  void set(const Eigen::Vector2d& p, const Eigen::Vector2d& q) noexcept {
    p_ = p;
    q_ = q;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero(), q_ = Eigen::Vector2d::Zero();
};

/// P2D: r = U (R p + t - q), U upper triangular with U^T U = Sigma_q^-1.
class PointToDistributionCost final : public ceres::SizedCostFunction<2, 3> {
 public:
  PointToDistributionCost() = default;
  PointToDistributionCost(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                          const Eigen::Matrix2d& sqrt_info)
      : p_(p), q_(q), u_(sqrt_info) {}
  static PointToDistributionCost* Create(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                                         const Eigen::Matrix2d& sqrt_info) {
    return new PointToDistributionCost(p, q, sqrt_info);
  }
  void set(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
           const Eigen::Matrix2d& sqrt_info) noexcept {
    p_ = p;
    q_ = q;
    u_ = sqrt_info;
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero(), q_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d u_ = Eigen::Matrix2d::Identity();
};

}  // namespace bfar::odometry
