// The registration costs: analytic Jacobians against numeric ones
// (ceres::GradientChecker), the P2D square-root information, the weighted
// robust loss against Ceres' own losses, and known-offset recovery with
// each cost through the Registration.
#include <gtest/gtest.h>

#include <ceres/gradient_checker.h>
#include <ceres/loss_function.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "bfar/odometry/costs.hpp"
#include "bfar/odometry/keyframes.hpp"
#include "bfar/odometry/registration.hpp"
#include "bfar/odometry/robust_loss.hpp"
#include "bfar/odometry/surface_points.hpp"
#include "registration_scene.hpp"
#include "surface_test_support.hpp"
#include "../test_units.hpp"

namespace bfar::odometry {
namespace {

using bfar::test::kRadPerDeg;

// An anisotropic target covariance: 1 m^2 along a wall at 30 deg, 0.01 m^2 across.
Eigen::Matrix2d anisotropic_covariance() {
  const double a = 30.0 * kRadPerDeg;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r * Eigen::Vector2d(1.0, 0.01).asDiagonal() * r.transpose();
}

void expect_jacobian_ok(const ceres::CostFunction& cost, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::vector<const ceres::Manifold*> manifolds{nullptr};
  ceres::NumericDiffOptions numeric;
  ceres::GradientChecker checker(&cost, &manifolds, numeric);
  for (int trial = 0; trial < 20; ++trial) {
    double x[3] = {5.0 * u(rng), 5.0 * u(rng), std::numbers::pi * u(rng)};
    const double* blocks[] = {x};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(blocks, 1e-7, &results)) << results.error_log;
    EXPECT_LT(results.maximum_relative_error, 1e-7);
  }
}

TEST(Costs, AnalyticJacobiansMatchNumericDifferentiation) {
  const Eigen::Vector2d p(12.0, -3.5), q(11.0, 4.0);
  const Eigen::Vector2d n = Eigen::Vector2d(0.3, -1.0).normalized();
  const std::unique_ptr<PointToLineCost> p2l(PointToLineCost::Create(p, q, n));
  const std::unique_ptr<PointToPointCost> p2p(PointToPointCost::Create(p, q));
  SurfacePoint target;
  ASSERT_TRUE(make_surface_point(q, anisotropic_covariance(), 10, Eigen::Vector2d::Zero(), 1e5,
                                 target));
  const std::unique_ptr<PointToDistributionCost> p2d(
      PointToDistributionCost::Create(p, q, target.sqrt_info));
  expect_jacobian_ok(*p2l, 1);
  expect_jacobian_ok(*p2p, 2);
  expect_jacobian_ok(*p2d, 3);
}

TEST(Costs, ResidualsAreTheDistancesTheyClaim) {
  // Pose: 90 deg turn and a shift; p maps to (1 - 2, 5 + 4) = (-1, 9).
  const double x[3] = {1.0, 5.0, std::numbers::pi / 2.0};
  const double* blocks[] = {x};
  const Eigen::Vector2d p(4.0, 2.0), q(0.0, 10.0);
  double r[2];
  PointToPointCost(p, q).Evaluate(blocks, r, nullptr);
  EXPECT_NEAR(r[0], -1.0, 1e-12);
  EXPECT_NEAR(r[1], -1.0, 1e-12);
  PointToLineCost(p, q, Eigen::Vector2d(0.0, 1.0)).Evaluate(blocks, r, nullptr);
  EXPECT_NEAR(r[0], -1.0, 1e-12);
}

TEST(Costs, PointToDistributionUsesTheUpperFactorOfTheInformation) {
  const Eigen::Matrix2d sigma = anisotropic_covariance();
  const Eigen::Matrix2d omega = sigma.inverse();
  SurfacePoint target;
  ASSERT_TRUE(make_surface_point(Eigen::Vector2d(3.0, 4.0), sigma, 10, Eigen::Vector2d::Zero(),
                                 1e5, target));
  const Eigen::Matrix2d& u = target.sqrt_info;
  EXPECT_EQ(u(1, 0), 0.0);  // upper triangular
  EXPECT_LT((u.transpose() * u - omega).norm(), 1e-9 * omega.norm());
  // Eigen's LLT gives Omega = L L^T; the public CFEAR code uses this L as
  // the square-root information, which is wrong for anisotropic Sigma.
  const Eigen::Matrix2d lower = omega.llt().matrixL();
  const double x[3] = {0.0, 0.0, 0.0};
  const double* blocks[] = {x};
  double worst_lower_error = 0.0;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double dx = u01(rng), dy = u01(rng);  // two statements: argument order is unspecified
    const Eigen::Vector2d d(dx, dy);
    const Eigen::Vector2d p = target.mean + d;  // identity pose: R p + t - q = d
    double r[2];
    PointToDistributionCost(p, target.mean, u).Evaluate(blocks, r, nullptr);
    const double mahalanobis = d.dot(omega * d);
    EXPECT_NEAR(r[0] * r[0] + r[1] * r[1], mahalanobis, 1e-9 * mahalanobis);
    const double with_lower = (lower * d).squaredNorm();
    worst_lower_error = std::max(worst_lower_error, std::abs(with_lower - mahalanobis) / mahalanobis);
  }
  EXPECT_GT(worst_lower_error, 0.5);  // the lower factor is far off
  // Moving the distribution keeps the factor upper and the metric right.
  const io::Pose2 pose{2.0, -1.0, 0.7};
  const SurfacePoint moved = transformed(target, pose);
  EXPECT_EQ(moved.sqrt_info(1, 0), 0.0);
  const Eigen::Matrix2d omega_moved = moved.covariance.inverse();
  EXPECT_LT((moved.sqrt_info.transpose() * moved.sqrt_info - omega_moved).norm(),
            1e-9 * omega_moved.norm());
}

TEST(Costs, WeightedLossMatchesCeresLosses) {
  const double a = 0.1, w = 2.5;
  const ceres::HuberLoss huber(a);
  const ceres::CauchyLoss cauchy(a);
  for (const double s : {0.0, 1e-4, 0.005, 0.01, 0.02, 0.5, 9.0}) {
    double mine[3], ref[3];
    WeightedLoss(LossKind::huber, a, 1.0).Evaluate(s, mine);
    huber.Evaluate(s, ref);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(mine[k], ref[k], 1e-12 * (1.0 + std::abs(ref[k])));
    WeightedLoss(LossKind::cauchy, a, w).Evaluate(s, mine);
    cauchy.Evaluate(s, ref);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(mine[k], w * ref[k], 1e-12 * (1.0 + std::abs(w * ref[k])));
    }
    WeightedLoss(LossKind::none, a, w).Evaluate(s, mine);
    EXPECT_DOUBLE_EQ(mine[0], w * s);
    EXPECT_DOUBLE_EQ(mine[1], w);
    EXPECT_DOUBLE_EQ(mine[2], 0.0);
  }
}

TEST(Costs, ResidualWeightsFollowTheirDefinition) {
  SurfacePoint a, b;
  a.count = 10;
  b.count = 40;
  a.planarity = 0.9;
  b.planarity = 0.6;
  a.normal = Eigen::Vector2d(1.0, 0.0);
  b.normal = Eigen::Vector2d(std::cos(0.5), std::sin(0.5));
  EXPECT_DOUBLE_EQ(residual_weight(ResidualWeighting::uniform, a, b), 1.0);
  EXPECT_DOUBLE_EQ(residual_weight(ResidualWeighting::count, a, b), 0.25);
  EXPECT_NEAR(residual_weight(ResidualWeighting::direction, a, b), std::cos(0.5), 1e-15);
  EXPECT_NEAR(residual_weight(ResidualWeighting::planarity, a, b), 0.6 / 0.9, 1e-15);
  EXPECT_NEAR(residual_weight(ResidualWeighting::combined, a, b),
              0.25 + std::cos(0.5) + 0.6 / 0.9, 1e-15);
}

// The scene of registration_scene.hpp: registering one-to-many from the
// identity must find `truth`.
void expect_recovers_offset(CostKind cost, LossKind loss, double tol_m, double tol_deg) {
  const io::Pose2 truth{0.5, -0.3, 3.0 * kRadPerDeg};
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(truth, scene));
  const std::vector<SurfacePoint>& source = scene.source;
  const KeyframeWindow& window = scene.window;

  RegistrationSettings settings;
  settings.cost = cost;
  settings.loss = loss;
  settings.association_distance_m = 3.0;
  Registration registration;
  const RegistrationResult result = registration.align(source, window, io::Pose2{}, settings);
  ASSERT_TRUE(result.converged) << to_string(result.status);
  EXPECT_EQ(result.status, RegistrationStatus::converged);
  EXPECT_NEAR(result.pose.x, truth.x, tol_m) << to_string(cost);
  EXPECT_NEAR(result.pose.y, truth.y, tol_m) << to_string(cost);
  EXPECT_NEAR(result.pose.yaw / kRadPerDeg, truth.yaw / kRadPerDeg, tol_deg) << to_string(cost);
  EXPECT_GE(result.correspondences, 3 * source.size() / 2);  // one-to-many
  EXPECT_GT(result.inliers, 0u);
  EXPECT_LE(result.inliers, result.correspondences);
  EXPECT_GE(result.rounds, 2);
  EXPECT_GT(result.iterations, 0);
  EXPECT_LT(result.final_cost, result.initial_cost);
  EXPECT_EQ(registration.correspondences().size(), result.correspondences);
}

TEST(Costs, PointToLineRecoversAKnownOffset) {
  expect_recovers_offset(CostKind::p2l, LossKind::huber, 0.01, 0.03);
}
TEST(Costs, PointToPointRecoversAKnownOffset) {
  expect_recovers_offset(CostKind::p2p, LossKind::huber, 0.06, 0.1);
}
TEST(Costs, PointToDistributionRecoversAKnownOffset) {
  expect_recovers_offset(CostKind::p2d, LossKind::huber, 0.01, 0.03);
}
TEST(Costs, CauchyAndNoLossRecoverTheOffsetToo) {
  expect_recovers_offset(CostKind::p2l, LossKind::cauchy, 0.01, 0.03);
  expect_recovers_offset(CostKind::p2l, LossKind::none, 0.01, 0.03);
}

TEST(Registration, ReportsWhyItCannotRegister) {
  Registration registration;
  RegistrationSettings settings;
  std::vector<SurfacePoint> source(20);
  KeyframeWindow empty(2, 3.0);
  RegistrationResult r = registration.align(source, empty, io::Pose2{1.0, 2.0, 0.1}, settings);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, RegistrationStatus::no_keyframes);
  EXPECT_EQ(r.pose.x, 1.0);

  KeyframeWindow window(2, 3.0);
  const auto points = test::sample_world(test::corner_world(), io::Pose2{}, 15.0, 0.03, 3);
  std::vector<SurfacePoint> target;
  SurfaceExtractor extractor;
  extractor.extract(points, SurfaceSettings{}, target);
  window.add(0, 0, io::Pose2{}, target);
  r = registration.align(std::span(target).first(5), window, io::Pose2{}, settings);
  EXPECT_EQ(r.status, RegistrationStatus::too_few_surface_points);
  // A guess 50 m away finds nothing to associate with.
  r = registration.align(target, window, io::Pose2{50.0, 50.0, 0.0}, settings);
  EXPECT_EQ(r.status, RegistrationStatus::too_few_correspondences);
  EXPECT_EQ(r.pose.x, 50.0);
  EXPECT_FALSE(std::string(to_string(r.status)).empty());
}

}  // namespace
}  // namespace bfar::odometry
