// Registration (odometry/registration.hpp) against Ceres' own formulation,
// the textbook problem of one residual block per correspondence with a
// WeightedLoss each: the rows of the one function over all correspondences
// (cost_model.hpp) are the rows and Jacobian Ceres assembles for it, bit for
// bit, plus one row that completes its cost, so that cost and gradient
// match; the normal equations summed without the rows are theirs; TinySolver
// on the rows, and on the four square-root rows registration hands it,
// reaches the minimum ceres::Solve finds, and one
// round stops where ceres::Solve stops; and the statuses a failed solve
// reports (not_converged, solver_failed, non_finite), each with the guess as
// the pose.
#include <gtest/gtest.h>

#include <ceres/problem.h>
#include <ceres/solver.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "bfar/odometry/cost_model.hpp"
#include "bfar/odometry/costs.hpp"
#include "bfar/odometry/registration.hpp"
#include "bfar/odometry/robust_loss.hpp"
#include "bfar/odometry/square_root_rows.hpp"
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

// The textbook formulation: one residual block per correspondence, its own
// cost object, and a WeightedLoss unless the loss is none and the weights
// uniform.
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

// The model as TinySolver's function (as registration.cpp hands it over).
struct Rows {
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 3 };
  const CostModel* model = nullptr;
  bool operator()(const double* x, double* f, double* j) const {
    model->evaluate(x, f, j);
    return true;
  }
  int NumResiduals() const { return model->rows(); }
};

// The same model as the four rows registration hands TinySolver
// (square_root_rows.hpp).
struct SquareRoots {
  using Scalar = double;
  enum { NUM_RESIDUALS = kSquareRootRows, NUM_PARAMETERS = 3 };
  const CostModel* model = nullptr;
  bool operator()(const double* x, double* f, double* j) const {
    CostModel::NormalEquations ne;
    model->normal_equations(x, ne);
    square_root_rows(ne, f, j);
    return true;
  }
};

// TinySolver on `function` from `start` with tolerances that leave it at the
// minimum.
struct Solved {
  Eigen::Vector3d x;
  double final_cost = 0.0;
  bool hit_iteration_limit = false;
};
template <class Function>
Solved solve_tightly(const Function& function, const double* start) {
  ceres::TinySolver<Function> solver;
  solver.options.max_num_iterations = 200;
  solver.options.function_tolerance = 1e-20;
  solver.options.gradient_tolerance = 1e-15;
  solver.options.parameter_tolerance = 1e-15;
  Solved out{Eigen::Vector3d(start[0], start[1], start[2])};
  const auto& summary = solver.Solve(function, &out.x);
  out.final_cost = summary.final_cost;
  out.hit_iteration_limit = summary.status == ceres::TinySolver<Function>::HIT_MAX_ITERATIONS;
  return out;
}

bool near(double a, double b, double relative) {
  return std::abs(a - b) <= relative * (1.0 + std::abs(b));
}

// Every cost, loss and weighting on the associations of a round started
// off the truth (residuals on both sides of the Huber knee).
template <class Check>
void for_every_problem(Check check) {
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
        Registration registration;
        registration.align(scene.source, scene.window, io::Pose2{0.2, -0.1, 1.0 * kRadPerDeg},
                           settings);
        const std::span<const Correspondence> matches = registration.correspondences();
        ASSERT_GT(matches.size(), 100u) << what;
        const std::unique_ptr<CostModel> model = make_cost_model(kind);
        model->clear(loss, settings.loss_scale);
        for (const Correspondence& m : matches) {
          model->add(scene.source[m.source], scene.window[m.keyframe].points[m.target], m.weight);
        }
        double x_ref[3] = {0.1, 0.05, -0.5 * kRadPerDeg};
        PerCorrespondenceProblem reference(kind, loss, weighting == ResidualWeighting::uniform,
                                           x_ref, matches, scene.source, scene.window);
        check(what, kind, *model, reference.problem(), x_ref, matches, scene);
      }
    }
  }
}

TEST(Registration, RowsAreCeresRowsPlusOneForTheCostAndGiveItsGradient) {
  for_every_problem([](const std::string& what, CostKind, const CostModel& model,
                       ceres::Problem& reference, const double* x,
                       std::span<const Correspondence>, const test::RegistrationScene&) {
    double cost = 0.0;
    std::vector<double> residuals, gradient;
    ceres::CRSMatrix crs;
    ASSERT_TRUE(reference.Evaluate(ceres::Problem::EvaluateOptions(), &cost, &residuals,
                                   &gradient, &crs));
    const int n = model.rows();
    ASSERT_EQ(static_cast<std::size_t>(n), residuals.size() + 1) << what;
    ASSERT_EQ(crs.num_cols, 3) << what;
    std::vector<double> f(n), jacobian(3 * static_cast<std::size_t>(n));
    model.evaluate(x, f.data(), jacobian.data());
    // The rows Ceres assembles, bit for bit (EXPECT_EQ on doubles is exact).
    for (int i = 0; i + 1 < n; ++i) {
      ASSERT_EQ(f[i], residuals[i]) << what << " row " << i;
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(jacobian[c * n + i], crs.values[3 * i + c]) << what << " row " << i;
      }
    }
    for (int c = 0; c < 3; ++c) EXPECT_EQ(jacobian[c * n + n - 1], 0.0) << what;
    // The last row completes Ceres' cost (0 without a loss).
    double half_norm = 0.0;
    for (const double v : f) half_norm += 0.5 * v * v;
    EXPECT_TRUE(near(half_norm, cost, 1e-12)) << what << ": " << half_norm << " vs " << cost;
    EXPECT_TRUE(near(model.start(x).cost, cost, 1e-12)) << what;
    EXPECT_TRUE(model.start(x).residuals_finite) << what;
    // J^T f is Ceres' gradient (summed in another order: near, not equal).
    for (int c = 0; c < 3; ++c) {
      double g = 0.0;
      for (int i = 0; i < n; ++i) g += jacobian[c * n + i] * f[i];
      EXPECT_TRUE(near(g, gradient[c], 1e-12)) << what << " gradient " << c << ": " << g
                                               << " vs " << gradient[c];
    }
  });
}

// What registration's solver reads of the rows (cost_model.hpp,
// normal_equations()): J^T J, J^T f and |f|^2 of evaluate()'s rows and
// Jacobian, summed in another order (near, not equal), and the same |f|^2
// from squared_norm().
TEST(Registration, NormalEquationsAreThoseOfTheRows) {
  for_every_problem([](const std::string& what, CostKind, const CostModel& model,
                       ceres::Problem&, const double* x, std::span<const Correspondence>,
                       const test::RegistrationScene&) {
    const int n = model.rows();
    Eigen::VectorXd f(n);
    Eigen::Matrix<double, Eigen::Dynamic, 3> jacobian(n, 3);
    model.evaluate(x, f.data(), jacobian.data());
    CostModel::NormalEquations ne;
    model.normal_equations(x, ne);
    const Eigen::Matrix3d jtj = jacobian.transpose() * jacobian;
    const Eigen::Vector3d jtf = jacobian.transpose() * f;
    for (int r = 0; r < 3; ++r) {
      EXPECT_TRUE(near(ne.jtf[r], jtf[r], 1e-12)) << what << " J^T f " << r;
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(near(ne.jtj(r, c), jtj(r, c), 1e-12)) << what << " J^T J " << r << c;
      }
    }
    EXPECT_TRUE(near(ne.f2, f.squaredNorm(), 1e-12)) << what;
    EXPECT_EQ(model.squared_norm(x), ne.f2) << what;
    EXPECT_GT(ne.jtf.norm(), 0.0) << what;  // off the minimum: a gradient to compare
  });
}

TEST(Registration, TinySolverOnTheRowsReachesTheMinimumCeresSolveFinds) {
  for_every_problem([](const std::string& what, CostKind kind, const CostModel& model,
                       ceres::Problem& reference, double* x_ref,
                       std::span<const Correspondence> matches,
                       const test::RegistrationScene& scene) {
    const double start[3] = {x_ref[0], x_ref[1], x_ref[2]};
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.logging_type = ceres::SILENT;
    options.max_num_iterations = 200;
    options.function_tolerance = 1e-15;
    options.gradient_tolerance = 1e-15;
    options.parameter_tolerance = 1e-15;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &reference, &summary);
    ASSERT_TRUE(summary.IsSolutionUsable()) << what;

    // TinySolver on the rows, and on the four square-root rows registration
    // hands it: the same minimum.
    const Solved tiny = solve_tightly(Rows{&model}, start);
    const Solved roots = solve_tightly(SquareRoots{&model}, start);
    for (const auto& [solved, rows] : {std::pair{tiny, "rows"}, std::pair{roots, "square-root rows"}}) {
      EXPECT_FALSE(solved.hit_iteration_limit) << what << ", " << rows;
      EXPECT_NEAR(solved.x[0], x_ref[0], 1e-7) << what << ", " << rows;
      EXPECT_NEAR(solved.x[1], x_ref[1], 1e-7) << what << ", " << rows;
      EXPECT_NEAR(solved.x[2], x_ref[2], 1e-8) << what << ", " << rows;
      EXPECT_TRUE(near(solved.final_cost, summary.final_cost, 1e-9)) << what << ", " << rows;
    }
    const Eigen::Vector3d& x = tiny.x;
    // The solved pose moved: the comparison is not of two untouched guesses.
    EXPECT_GT(std::hypot(x[0] - start[0], x[1] - start[1]), 1e-3) << what;

    // Inliers as registration counts them: |r|^2 <= scale^2 at the solution.
    std::size_t within = 0;
    const double* blocks[] = {x.data()};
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
    EXPECT_EQ(model.count_within(x.data(), 0.01), within) << what;
  });
}

// One round with the default tolerance and iteration limit stops where
// ceres::Solve stops on the textbook problem of the same associations: at the
// same iteration (Ceres' relative cost-change test) and at the pose the last
// step was tried from (Ceres keeps it; TinySolver alone would take the
// step, about 1e-4 m further).
TEST(Registration, OneRoundStopsWhereCeresSolveStops) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  int compared = 0;
  for (const CostKind kind : {CostKind::p2l, CostKind::p2p, CostKind::p2d}) {
    for (const LossKind loss : {LossKind::none, LossKind::huber, LossKind::cauchy}) {
      const std::string what = std::string(to_string(kind)) + "/" + std::string(to_string(loss));
      RegistrationSettings settings;
      settings.cost = kind;
      settings.loss = loss;
      settings.weighting = ResidualWeighting::combined;
      settings.max_rounds = 1;
      settings.coarse_association_factor = 1.0;
      const io::Pose2 guess{0.35, -0.2, 2.0 * kRadPerDeg};
      Registration registration;
      const RegistrationResult r = registration.align(scene.source, scene.window, guess, settings);
      const std::span<const Correspondence> matches = registration.correspondences();
      ASSERT_GT(matches.size(), 100u) << what;
      double x[3] = {guess.x, guess.y, guess.yaw};
      PerCorrespondenceProblem reference(kind, loss, false, x, matches, scene.source,
                                         scene.window);
      ceres::Solver::Options options;
      options.linear_solver_type = ceres::DENSE_QR;
      options.logging_type = ceres::SILENT;
      options.max_num_iterations = settings.max_iterations;
      options.function_tolerance = settings.solver_function_tolerance;
      ceres::Solver::Summary summary;
      ceres::Solve(options, &reference.problem(), &summary);
      EXPECT_EQ(r.converged, summary.termination_type == ceres::CONVERGENCE) << what;
      if (!r.converged) continue;
      ++compared;
      EXPECT_NEAR(r.pose.x, x[0], 1e-9) << what;
      EXPECT_NEAR(r.pose.y, x[1], 1e-9) << what;
      EXPECT_NEAR(r.pose.yaw, x[2], 1e-10) << what;
      EXPECT_TRUE(near(r.final_cost, summary.final_cost, 1e-9)) << what;
      // The count registration reported with Ceres (its iteration 0 included).
      EXPECT_EQ(r.iterations, summary.num_successful_steps + summary.num_unsuccessful_steps)
          << what;
    }
  }
  EXPECT_GE(compared, 6);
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
  EXPECT_EQ(r.iterations, 2);  // the start and the one step allowed, as Ceres counted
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
  // NaN comparison is false), and every P2L residual n^T d is NaN, so the
  // round cannot start.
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
  // A Cauchy loss of scale 0 (the config would refuse it; align() takes
  // settings as given): rho = 0 * log(inf) = NaN for every residual, while
  // the plain residuals stay finite: the round's cost is NaN.
  RegistrationSettings settings;
  settings.loss = LossKind::cauchy;
  settings.loss_scale = 0.0;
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
