#include "bfar/odometry/registration.hpp"

#include <ceres/problem.h>
#include <ceres/solver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "bfar/odometry/cost_model.hpp"
#include "bfar/odometry/robust_loss.hpp"

namespace bfar::odometry {
namespace {

double similarity(double a, double b) noexcept {
  const double hi = std::max(a, b);
  return hi > 0.0 ? std::min(a, b) / hi : 1.0;
}

// w_ij from the moved source normal and the two points' statistics.
double weight_of(ResidualWeighting weighting, const Eigen::Vector2d& source_normal_world,
                 const SurfacePoint& source, const SurfacePoint& target) noexcept {
  const double count = similarity(source.count, target.count);
  const double direction = std::max(0.0, source_normal_world.dot(target.normal));
  const double planarity = similarity(source.planarity, target.planarity);
  switch (weighting) {
    case ResidualWeighting::uniform: return 1.0;
    case ResidualWeighting::count: return count;
    case ResidualWeighting::direction: return direction;
    case ResidualWeighting::planarity: return planarity;
    case ResidualWeighting::combined: return count + direction + planarity;
  }
  return 1.0;
}

template <class T>
T& pooled(std::vector<std::unique_ptr<T>>& pool, std::size_t i) {
  while (pool.size() <= i) pool.push_back(std::make_unique<T>());
  return *pool[i];
}

bool finite3(const double* x) noexcept {
  return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]);
}

ceres::Solver::Options solver_options(const RegistrationSettings& s) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = s.max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = s.solver_function_tolerance;
  return options;
}

ceres::Problem::Options problem_options() {
  ceres::Problem::Options options;
  // The costs and losses belong to the pools of the Workspace.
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

double residual_weight(ResidualWeighting weighting, const SurfacePoint& source_world,
                       const SurfacePoint& target) noexcept {
  return weight_of(weighting, source_world.normal, source_world, target);
}

// What the steps keep from round to round and scan to scan. Members are
// destroyed in reverse order: the problem before the costs and losses it
// points to.
struct Registration::Workspace {
  std::array<std::unique_ptr<CostModel>, 3> models;  ///< by CostKind, made on first use
  CostModel* model = nullptr;                        ///< that of the current align()
  std::vector<std::unique_ptr<WeightedLoss>> losses;
  ceres::Solver::Options solver;
  /// The current round's (made by build(); after align() returns it still
  /// points to that call's pose, and is only ever rebuilt).
  std::optional<ceres::Problem> problem;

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

void Registration::associate(std::span<const SurfacePoint> source, const KeyframeWindow& window,
                             const io::Pose2& pose, double gate,
                             const RegistrationSettings& settings) {
  matches_.clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double gate2 = gate * gate;
  const double cos_gate = std::cos(settings.normal_angle_gate_deg * std::numbers::pi / 180.0);
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Keyframe& keyframe = window[k];
    const SpatialHash& index = keyframe.index;
    const auto reach = static_cast<std::int32_t>(std::ceil(gate / index.cell_size() - 1e-9));
    for (std::size_t i = 0; i < source.size(); ++i) {
      const SurfacePoint& src = source[i];
      const Eigen::Vector2d m(c * src.mean.x() - s * src.mean.y() + pose.x,
                              s * src.mean.x() + c * src.mean.y() + pose.y);
      const Eigen::Vector2d n(c * src.normal.x() - s * src.normal.y(),
                              s * src.normal.x() + c * src.normal.y());
      const CellCoord centre = index.coord(m.x(), m.y());
      double best = gate2;
      std::int64_t best_j = -1;
      for (std::int32_t dy = -reach; dy <= reach; ++dy) {
        for (std::int32_t dx = -reach; dx <= reach; ++dx) {
          for (const std::uint32_t j : index.points_in(centre.ix + dx, centre.iy + dy)) {
            const SurfacePoint& tgt = keyframe.points[j];
            const double d2 = (tgt.mean - m).squaredNorm();
            // Ties go to the lower index, which is deterministic.
            if (d2 > best || (d2 == best && best_j >= 0 && j > best_j)) continue;
            if (n.dot(tgt.normal) < cos_gate) continue;
            best = d2;
            best_j = j;
          }
        }
      }
      if (best_j < 0) continue;
      const SurfacePoint& tgt = keyframe.points[static_cast<std::size_t>(best_j)];
      matches_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k),
                          static_cast<std::uint32_t>(best_j),
                          weight_of(settings.weighting, n, src, tgt)});
    }
  }
}

void Registration::build(std::span<const SurfacePoint> source, const KeyframeWindow& window,
                         const RegistrationSettings& settings, double* x) {
  Workspace& ws = *workspace_;
  // A weighted or robust loss only where it changes something (w = 1 and
  // rho(s) = s is the plain squared norm).
  const bool needs_loss =
      settings.loss != LossKind::none || settings.weighting != ResidualWeighting::uniform;
  ceres::Problem& problem = ws.problem.emplace(problem_options());
  problem.AddParameterBlock(x, 3);
  for (std::size_t m = 0; m < matches_.size(); ++m) {
    const Correspondence& match = matches_[m];
    ceres::LossFunction* loss = nullptr;
    if (needs_loss) {
      WeightedLoss& l = pooled(ws.losses, m);
      l.set(settings.loss, settings.loss_scale, match.weight);
      loss = &l;
    }
    ceres::CostFunction* cost =
        ws.model->cost(m, source[match.source], window[match.keyframe].points[match.target]);
    problem.AddResidualBlock(cost, loss, x);
  }
}

Registration::SolveEnd Registration::solve(int round, double* x, RegistrationResult& result) {
  Workspace& ws = *workspace_;
  ceres::Solver::Summary summary;
  ceres::Solve(ws.solver, &*ws.problem, &summary);  // updates x, the problem's block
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
  const CostModel& model = *workspace_->model;
  const double limit2 = settings.loss_scale * settings.loss_scale;
  std::size_t inliers = 0;
  for (std::size_t m = 0; m < matches_.size(); ++m) {
    if (settings.loss == LossKind::none || model.squared_norm(m, x) <= limit2) ++inliers;
  }
  return inliers;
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
  workspace_->model = &workspace_->model_of(settings.cost);
  workspace_->solver = solver_options(settings);

  double x[3] = {guess.x, guess.y, guess.yaw};
  bool converged = false;
  for (int round = 0; round < settings.max_rounds; ++round) {
    const bool coarse = coarse_round(round, settings);
    const double gate =
        settings.association_distance_m * (coarse ? settings.coarse_association_factor : 1.0);
    const double before[3] = {x[0], x[1], x[2]};
    associate(source, window, {x[0], x[1], x[2]}, gate, settings);
    result.rounds = round + 1;
    result.correspondences = matches_.size();
    if (matches_.size() < static_cast<std::size_t>(settings.min_correspondences)) {
      result.status = RegistrationStatus::too_few_correspondences;
      return result;
    }
    build(source, window, settings, x);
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
