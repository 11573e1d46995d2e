// Registration (odometry/registration.hpp) as Ceres sees it: the one
// residual block over all correspondences (cost_model.hpp) against the
// formulation it replaced, one block per correspondence with a WeightedLoss
// each, compared bit for bit (cost, residuals, Jacobian, the solved pose);
// and the statuses a failed solve reports (not_converged, solver_failed,
// non_finite), each with the guess as the pose.
#include <gtest/gtest.h>

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "bfar/odometry/cost_model.hpp"
#include "bfar/odometry/costs.hpp"
#include "bfar/odometry/registration.hpp"
#include "bfar/odometry/robust_loss.hpp"
#include "registration_scene.hpp"
#include "../test_units.hpp"

namespace bfar::odometry {
namespace {

using bfar::test::kRadPerDeg;
const io::Pose2 kTruth{0.5, -0.3, 3.0 * kRadPerDeg};

ceres::Problem::Options unowned() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  return options;
}

// The registration's solver (registration.cpp) with the default settings.
ceres::Solver::Options registration_solver() {
  const RegistrationSettings s;
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.max_num_iterations = s.max_iterations;
  options.function_tolerance = s.solver_function_tolerance;
  return options;
}

// The formulation registration used before: one residual block per
// correspondence, its own cost object, and a WeightedLoss unless the loss
// is none and the weights uniform.
class PerCorrespondenceProblem {
 public:
  PerCorrespondenceProblem(CostKind kind, LossKind loss, bool uniform, double* x,
                           std::span<const Correspondence> matches,
                           std::span<const SurfacePoint> source, const KeyframeWindow& window)
      : problem_(unowned()) {
    const double scale = RegistrationSettings{}.loss_scale;
    problem_.AddParameterBlock(x, 3);
    for (const Correspondence& m : matches) {
      const SurfacePoint& p = source[m.source];
      const SurfacePoint& q = window[m.keyframe].points[m.target];
      switch (kind) {
        case CostKind::p2l:
          costs_.push_back(std::make_unique<PointToLineCost>(p.mean, q.mean, q.normal));
          break;
        case CostKind::p2p: costs_.push_back(std::make_unique<PointToPointCost>(p.mean, q.mean)); break;
        case CostKind::p2d:
          costs_.push_back(std::make_unique<PointToDistributionCost>(p.mean, q.mean, q.sqrt_info));
          break;
      }
      ceres::LossFunction* l = nullptr;
      if (loss != LossKind::none || !uniform) {
        losses_.push_back(std::make_unique<WeightedLoss>(loss, scale, m.weight));
        l = losses_.back().get();
      }
      problem_.AddResidualBlock(costs_.back().get(), l, x);
    }
  }
  ceres::Problem& problem() { return problem_; }

 private:
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  std::vector<std::unique_ptr<WeightedLoss>> losses_;
  ceres::Problem problem_;
};

struct Evaluation {
  double cost = 0.0;
  std::vector<double> residuals, gradient;
  ceres::CRSMatrix jacobian;
};

Evaluation evaluate(ceres::Problem& problem) {
  Evaluation e;
  EXPECT_TRUE(problem.Evaluate(ceres::Problem::EvaluateOptions(), &e.cost, &e.residuals,
                               &e.gradient, &e.jacobian));
  return e;
}

// Same bits: EXPECT_EQ on doubles is exact.
void expect_same(const Evaluation& a, const Evaluation& b, const std::string& what) {
  EXPECT_EQ(a.cost, b.cost) << what;
  ASSERT_EQ(a.residuals.size(), b.residuals.size()) << what;
  for (std::size_t i = 0; i < a.residuals.size(); ++i) {
    ASSERT_EQ(a.residuals[i], b.residuals[i]) << what << " row " << i;
  }
  ASSERT_EQ(a.jacobian.values.size(), b.jacobian.values.size()) << what;
  for (std::size_t i = 0; i < a.jacobian.values.size(); ++i) {
    ASSERT_EQ(a.jacobian.values[i], b.jacobian.values[i]) << what << " entry " << i;
  }
  // Ceres sums the gradient per block: another order, so only near.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.gradient[k], b.gradient[k], 1e-12 * (1.0 + std::abs(b.gradient[k]))) << what;
  }
}

TEST(Registration, OneBlockIsBitForBitTheProblemOfOneBlockPerCorrespondence) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  for (const CostKind kind : {CostKind::p2l, CostKind::p2p, CostKind::p2d}) {
    for (const LossKind loss : {LossKind::none, LossKind::huber, LossKind::cauchy}) {
      for (const ResidualWeighting weighting :
           {ResidualWeighting::uniform, ResidualWeighting::combined}) {
        const std::string what = std::string(to_string(kind)) + "/" +
                                 std::string(to_string(loss)) + "/" +
                                 std::string(to_string(weighting));
        RegistrationSettings settings;
        settings.cost = kind;
        settings.loss = loss;
        settings.weighting = weighting;
        // The associations of a round started from a guess off the truth
        // (residuals on both sides of the Huber knee).
        Registration registration;
        registration.align(scene.source, scene.window, io::Pose2{0.2, -0.1, 1.0 * kRadPerDeg},
                           settings);
        const std::span<const Correspondence> matches = registration.correspondences();
        ASSERT_GT(matches.size(), 100u) << what;

        double x_ref[3] = {0.1, 0.05, -0.5 * kRadPerDeg};
        double x_one[3] = {x_ref[0], x_ref[1], x_ref[2]};
        PerCorrespondenceProblem reference(kind, loss, weighting == ResidualWeighting::uniform,
                                           x_ref, matches, scene.source, scene.window);
        const std::unique_ptr<CostModel> model = make_cost_model(kind);
        model->clear(loss, settings.loss_scale);
        for (const Correspondence& m : matches) {
          model->add(scene.source[m.source], scene.window[m.keyframe].points[m.target], m.weight);
        }
        ceres::Problem one(unowned());
        one.AddResidualBlock(&model->cost(), &model->loss(), x_one);
        expect_same(evaluate(one), evaluate(reference.problem()), what);

        ceres::Solver::Summary s_ref, s_one;
        ceres::Solve(registration_solver(), &reference.problem(), &s_ref);
        ceres::Solve(registration_solver(), &one, &s_one);
        for (int k = 0; k < 3; ++k) EXPECT_EQ(x_one[k], x_ref[k]) << what << " x[" << k << "]";
        EXPECT_EQ(s_one.initial_cost, s_ref.initial_cost) << what;
        EXPECT_EQ(s_one.final_cost, s_ref.final_cost) << what;
        EXPECT_EQ(s_one.num_successful_steps, s_ref.num_successful_steps) << what;
        EXPECT_EQ(s_one.num_unsuccessful_steps, s_ref.num_unsuccessful_steps) << what;
        EXPECT_EQ(s_one.termination_type, s_ref.termination_type) << what;
        // The solved pose moved: the comparison is not of two untouched guesses.
        EXPECT_GT(std::hypot(x_one[0] - 0.1, x_one[1] - 0.05), 1e-3) << what;

        // Inliers as registration counts them: |r|^2 <= scale^2 at the solution.
        std::size_t within = 0;
        const double* blocks[] = {x_one};
        for (const Correspondence& m : matches) {
          const SurfacePoint& p = scene.source[m.source];
          const SurfacePoint& q = scene.window[m.keyframe].points[m.target];
          double r[2] = {0.0, 0.0};
          if (kind == CostKind::p2l) PointToLineCost(p.mean, q.mean, q.normal).Evaluate(blocks, r, nullptr);
          if (kind == CostKind::p2p) PointToPointCost(p.mean, q.mean).Evaluate(blocks, r, nullptr);
          if (kind == CostKind::p2d) {
            PointToDistributionCost(p.mean, q.mean, q.sqrt_info).Evaluate(blocks, r, nullptr);
          }
          if (r[0] * r[0] + r[1] * r[1] <= 0.01) ++within;
        }
        EXPECT_EQ(model->count_within(x_one, 0.01), within) << what;
      }
    }
  }
}

TEST(Registration, StopsWithNotConvergedWhenRoundsAndIterationsRunOut) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  RegistrationSettings settings;
  settings.max_rounds = 1;  // the coarse round only: never a settled fine round
  settings.max_iterations = 1;
  const io::Pose2 guess{-0.5, 0.4, -2.0 * kRadPerDeg};
  Registration registration;
  const RegistrationResult r = registration.align(scene.source, scene.window, guess, settings);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, RegistrationStatus::not_converged);
  EXPECT_EQ(r.rounds, 1);
  EXPECT_LE(r.iterations, 2);  // Ceres' one iteration (steps counted with iteration 0)
  EXPECT_EQ(r.pose.x, guess.x);
  EXPECT_EQ(r.pose.y, guess.y);
  EXPECT_EQ(r.pose.yaw, guess.yaw);
  EXPECT_LT(r.final_cost, r.initial_cost);  // it did solve, just not to the end
  // With the rounds it needs, the same scan registers.
  const RegistrationResult ok =
      registration.align(scene.source, scene.window, guess, RegistrationSettings{});
  EXPECT_EQ(ok.status, RegistrationStatus::converged);
}

TEST(Registration, ReportsSolverFailedWhenTheResidualsAreNotFinite) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  // A keyframe whose normals are NaN: the normal gate lets them through (a
  // NaN comparison is false), and every P2L residual n^T d is NaN, so Ceres
  // cannot evaluate the first point and returns FAILURE.
  std::vector<SurfacePoint> broken(scene.window.latest().points);
  for (SurfacePoint& p : broken) p.normal.setConstant(std::numeric_limits<double>::quiet_NaN());
  KeyframeWindow window(1, 3.0);
  window.add(0, 0, io::Pose2{}, broken);
  RegistrationSettings settings;
  settings.cost = CostKind::p2l;
  const io::Pose2 guess{0.3, -0.2, 2.0 * kRadPerDeg};
  Registration registration;
  const RegistrationResult r = registration.align(scene.source, window, guess, settings);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, RegistrationStatus::solver_failed);
  EXPECT_GE(r.correspondences, static_cast<std::size_t>(settings.min_correspondences));
  EXPECT_EQ(r.pose.x, guess.x);
  EXPECT_EQ(r.pose.yaw, guess.yaw);
}

TEST(Registration, ReportsNonFiniteWhenTheCostIsNot) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  // A Cauchy loss of infinite scale (the config would refuse it; align()
  // takes settings as given): rho = inf * log(1) = NaN for every residual,
  // while residuals and Jacobians stay finite, so Ceres runs and ends on a
  // NaN cost.
  RegistrationSettings settings;
  settings.loss = LossKind::cauchy;
  settings.loss_scale = std::numeric_limits<double>::infinity();
  const io::Pose2 guess{0.3, -0.2, 2.0 * kRadPerDeg};
  Registration registration;
  const RegistrationResult r = registration.align(scene.source, scene.window, guess, settings);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, RegistrationStatus::non_finite) << to_string(r.status);
  EXPECT_EQ(r.pose.x, guess.x);
  EXPECT_EQ(r.pose.yaw, guess.yaw);
}

}  // namespace
}  // namespace bfar::odometry
