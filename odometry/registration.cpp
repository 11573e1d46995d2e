#include "bfar/odometry/registration.hpp"

#include <ceres/tiny_solver.h>

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "bfar/odometry/cost_model.hpp"
#include "bfar/odometry/square_root_rows.hpp"

namespace bfar::odometry {
namespace {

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

// What the steps keep from round to round and scan to scan: one CostModel
// per cost kind and the solver, on four rows whatever the round's size.
struct Registration::Workspace {
  // The round's CostModel as the function TinySolver minimises (0.5 |f|^2;
  // cost_model.hpp), handed over as the four rows of square_root_rows.hpp,
  // which give its steps the normal equations of all the correspondences'
  // rows. Always true: TinySolver's Update() returns on false before it
  // recomputes its cost, and would go on with the last one; rows that are
  // not finite make the cost NaN instead, and a step to such a pose is
  // rejected.
  //
  // Ceres stops when a step changes the cost by less than
  // function_tolerance times the cost at the current pose; TinySolver's
  // test is absolute. TinySolver evaluates the Jacobian at the start and
  // at every pose it accepts, before it tries the next step from there, so
  // each such evaluation sets the absolute tolerance from the cost there:
  // Ceres' rule (times 2: TinySolver compares changes of |f|^2). It also
  // keeps that pose and its cost in `accepted`: Ceres ends on the tolerance
  // there, not at the step's pose (solve()).
  struct Accepted {
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    double cost = 0.0;
  };
  struct RobustRows {
    using Scalar = double;
    enum { NUM_RESIDUALS = kSquareRootRows, NUM_PARAMETERS = 3 };
    const CostModel* model = nullptr;
    double relative_tolerance = 0.0;
    double* absolute_tolerance = nullptr;  ///< the solver's options.function_tolerance
    Accepted* accepted = nullptr;          ///< the last pose evaluated with its Jacobian
    bool operator()(const double* at, double* f, double* jacobian) const {
      if (jacobian == nullptr) {
        // A trial step: only its cost is read.
        f[0] = std::sqrt(model->squared_norm(at));
        f[1] = f[2] = f[3] = 0.0;
        return true;
      }
      CostModel::NormalEquations ne;
      model->normal_equations(at, ne);
      square_root_rows(ne, f, jacobian);
      *absolute_tolerance = relative_tolerance * ne.f2;
      accepted->pose = Eigen::Vector3d(at[0], at[1], at[2]);
      accepted->cost = 0.5 * ne.f2;
      return true;
    }
  };
  using Solver = ceres::TinySolver<RobustRows>;

  std::array<std::unique_ptr<CostModel>, 3> models;  ///< by CostKind, made on first use
  CostModel* model = nullptr;                        ///< that of the current align()
  Solver solver;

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
}

// Levenberg-Marquardt from x (TinySolver), stopping as Ceres does (see
// RobustRows). A start that is not finite leaves the solver rejecting every
// step at a NaN cost; only then are the rows checked again, for which kind
// of failure it was (no extra pass over the correspondences otherwise).
Registration::SolveEnd Registration::solve(int round, double* x, RegistrationResult& result,
                                           const RegistrationSettings& settings) {
  Workspace& ws = *workspace_;
  // TinySolver counts the start as iteration 0 and stops before the
  // max_num_iterations-th: max_iterations steps, as Ceres takes.
  ws.solver.options.max_num_iterations = settings.max_iterations + 1;
  Workspace::Solver::Parameters pose(x[0], x[1], x[2]);
  Workspace::Accepted accepted;
  const Workspace::RobustRows function{ws.model, settings.solver_function_tolerance,
                                       &ws.solver.options.function_tolerance, &accepted};
  const Workspace::Solver::Summary& summary = ws.solver.Solve(function, &pose);
  if (!std::isfinite(summary.initial_cost)) {
    // Plain residuals that are not finite, or a loss that is not.
    result.status = ws.model->start(x).residuals_finite ? RegistrationStatus::non_finite
                                                        : RegistrationStatus::solver_failed;
    return SolveEnd::failed;
  }
  double final_cost = summary.final_cost;
  // Ceres ends on the tolerance at the pose the step was tried from;
  // TinySolver moves on to the step's pose first.
  if (summary.status == Workspace::Solver::COST_CHANGE_TOO_SMALL) {
    pose = accepted.pose;
    final_cost = accepted.cost;
  }
  // Counted as Ceres counted them (its iteration 0, the start, included).
  result.iterations += summary.iterations;
  if (round == 0) result.initial_cost = summary.initial_cost;
  result.final_cost = final_cost;
  if (!pose.allFinite() || !std::isfinite(final_cost)) {
    result.status = RegistrationStatus::non_finite;
    return SolveEnd::failed;
  }
  x[0] = pose[0];
  x[1] = pose[1];
  x[2] = pose[2];
  return summary.status == Workspace::Solver::HIT_MAX_ITERATIONS ? SolveEnd::stopped
                                                                 : SolveEnd::converged;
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
  double x[3];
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
    const SolveEnd end = solve(round, x, result, settings);
    if (end == SolveEnd::failed) return result;
    converged = end == SolveEnd::converged;  // the solver's verdict on the last round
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
