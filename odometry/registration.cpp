#include "bfar/odometry/registration.hpp"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <array>
#include <cmath>

#include "bfar/odometry/cost_model.hpp"

namespace bfar::odometry {
namespace {

bool finite3(const double* x) noexcept {
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

ceres::Solver::Options solver_options() {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

ceres::Problem::Options problem_options() {
  ceres::Problem::Options options;
  // The cost and loss belong to the Workspace's CostModels.
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.disable_all_safety_checks = true;
  return options;
}

// Round 0 associates within the coarse gate (when it is wider).
bool coarse_round(int round, const RegistrationSettings& s) noexcept {
  return round == 0 && s.coarse_association_factor > 1.0;
}

// Step 3's stopping rule: a fine round that barely moved the pose.
bool settled(const double* before, const double* x, const RegistrationSettings& s) noexcept {
  const double moved = std::hypot(x[0] - before[0], x[1] - before[1]);
  const double turned = std::abs(io::wrap_angle(x[2] - before[2]));
  return moved < s.round_tolerance_m && turned < s.round_tolerance_rad;
}

}  // namespace

std::string_view to_string(RegistrationStatus status) noexcept {
  switch (status) {
    case RegistrationStatus::converged: return "converged";
    case RegistrationStatus::not_converged: return "not converged within the rounds/iterations";
    case RegistrationStatus::no_keyframes: return "no keyframes to register against";
    case RegistrationStatus::too_few_surface_points: return "too few surface points";
    case RegistrationStatus::too_few_correspondences: return "too few correspondences";
    case RegistrationStatus::solver_failed: return "solver failed";
    case RegistrationStatus::non_finite: return "non-finite solution";
  }
  return "?";
}

// What the steps keep from round to round and scan to scan: one Problem
// for the Registration's lifetime, whose one parameter block is `x` and
// whose one residual block is the current CostModel's (re-added only when
// the cost kind changes). Members are destroyed in reverse order: the
// problem before the cost and loss it points to.
struct Registration::Workspace {
  std::array<std::unique_ptr<CostModel>, 3> models;  ///< by CostKind, made on first use
  CostModel* model = nullptr;                        ///< that of the current align()
  ceres::Solver::Options solver = solver_options();
  double x[3] = {0.0, 0.0, 0.0};  ///< the pose being solved for (t_x, t_y, theta)
  ceres::Problem problem{problem_options()};
  ceres::ResidualBlockId block = nullptr;  ///< of `block_model`
  CostModel* block_model = nullptr;

  Workspace() { problem.AddParameterBlock(x, 3); }

  CostModel& model_of(CostKind kind) {
    auto& slot = models[static_cast<std::size_t>(kind)];
    if (!slot) slot = make_cost_model(kind);
    return *slot;
  }
};

Registration::Registration() : workspace_(std::make_unique<Workspace>()) {}
Registration::~Registration() = default;
Registration::Registration(Registration&&) noexcept = default;
Registration& Registration::operator=(Registration&&) noexcept = default;

std::span<const Correspondence> Registration::correspondences() const noexcept {
  return matches_;
}

void Registration::build(std::span<const SurfacePoint> source, const KeyframeWindow& window,
                         const RegistrationSettings& settings) {
  Workspace& ws = *workspace_;
  CostModel& model = *ws.model;
  model.clear(settings.loss, settings.loss_scale);
  for (const Correspondence& match : matches_) {
    model.add(source[match.source], window[match.keyframe].points[match.target], match.weight);
  }
  if (ws.block_model != &model) {
    if (ws.block != nullptr) ws.problem.RemoveResidualBlock(ws.block);
    ws.block = ws.problem.AddResidualBlock(&model.cost(), &model.loss(), ws.x);
    ws.block_model = &model;
  }
}

Registration::SolveEnd Registration::solve(int round, double* x, RegistrationResult& result) {
  Workspace& ws = *workspace_;
  ceres::Solver::Summary summary;
  ceres::Solve(ws.solver, &ws.problem, &summary);  // updates x, the problem's block
  result.iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
  if (round == 0) result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  if (summary.termination_type == ceres::FAILURE) {
    result.status = RegistrationStatus::solver_failed;
    return SolveEnd::failed;
  }
  if (!finite3(x) || !std::isfinite(summary.final_cost)) {
    result.status = RegistrationStatus::non_finite;
    return SolveEnd::failed;
  }
  return summary.termination_type == ceres::CONVERGENCE ? SolveEnd::converged : SolveEnd::stopped;
}

// Inliers: final residuals inside the loss's quadratic region.
std::size_t Registration::count_inliers(const double* x,
                                        const RegistrationSettings& settings) const {
  if (settings.loss == LossKind::none) return matches_.size();
  return workspace_->model->count_within(x, settings.loss_scale * settings.loss_scale);
}

RegistrationResult Registration::align(std::span<const SurfacePoint> source,
                                       const KeyframeWindow& window, const io::Pose2& guess,
                                       const RegistrationSettings& settings) {
  RegistrationResult result;
  result.pose = guess;
  matches_.clear();
  if (window.empty()) {
    result.status = RegistrationStatus::no_keyframes;
    return result;
  }
  if (source.size() < static_cast<std::size_t>(settings.min_surface_points)) {
    result.status = RegistrationStatus::too_few_surface_points;
    return result;
  }
  Workspace& ws = *workspace_;
  ws.model = &ws.model_of(settings.cost);
  ws.solver.max_num_iterations = settings.max_iterations;
  ws.solver.function_tolerance = settings.solver_function_tolerance;

  double* x = ws.x;
  x[0] = guess.x;
  x[1] = guess.y;
  x[2] = guess.yaw;
  bool converged = false;
  for (int round = 0; round < settings.max_rounds; ++round) {
    const bool coarse = coarse_round(round, settings);
    const double gate =
        settings.association_distance_m * (coarse ? settings.coarse_association_factor : 1.0);
    const double before[3] = {x[0], x[1], x[2]};
    associate(source, window, {x[0], x[1], x[2]}, gate, settings, matches_);
    result.rounds = round + 1;
    result.correspondences = matches_.size();
    if (matches_.size() < static_cast<std::size_t>(settings.min_correspondences)) {
      result.status = RegistrationStatus::too_few_correspondences;
      return result;
    }
    build(source, window, settings);
    const SolveEnd end = solve(round, x, result);
    if (end == SolveEnd::failed) return result;
    converged = end == SolveEnd::converged;  // Ceres' verdict on the last round
    if (!coarse && settled(before, x, settings)) {
      converged = true;
      break;
    }
  }

  result.converged = converged;
  if (!converged) {
    result.status = RegistrationStatus::not_converged;
    return result;
  }
  result.status = RegistrationStatus::converged;
  result.pose = {x[0], x[1], io::wrap_angle(x[2])};
  result.inliers = count_inliers(x, settings);
  return result;
}

}  // namespace bfar::odometry
