// One-to-many registration of a scan's surface points against the keyframe
// window with Ceres' TinySolver (CFEAR §III-D; docs/architecture.md,
// *Registration*).
//
// Round k (k = 0 .. max_rounds-1), from the current estimate T = T_{world<-scan},
// in four steps:
//  1. associate (association.hpp): every source surface point i, moved by
//     T (mean R mu_i + t, normal R n_i), is matched in EVERY keyframe of the
//     window to the nearest target j with |R mu_i + t - q_j| <= D and
//     R n_i . n_j >= cos(normal gate), through the keyframe's NearestGrid;
//     D = association_distance_m, times coarse_association_factor in round
//     0 (coarse to fine).
//  2. build: min_T sum_ij w_ij rho(|r_ij(T)|^2) as ONE function of the pose
//     over all correspondences in association order, with the configured
//     cost (its CostModel, cost_model.hpp: the rows and Jacobian Ceres
//     assembles for one LossFunction per correspondence, plus one row that
//     completes its cost).
//  3. solve: a few Levenberg-Marquardt iterations (ceres::TinySolver on
//     the 3 x 3 normal equations of those rows, handed over as their four
//     square-root rows, square_root_rows.hpp; one thread: deterministic; stopping as Ceres
//     does, at the pose a step was tried from when it changes the cost by
//     less than solver_function_tolerance times the cost there). Stop when
//     a fine round (one with D unscaled) moved T by less than
//     round_tolerance_m and round_tolerance_rad: the associations are a
//     fixed point.
//  4. evaluate (after the last round): the inliers of the final association.
// The result has converged when the rounds settled as in 3, or when the
// solver stopped on a tolerance (not the iteration limit) in the last
// round. Otherwise, or with fewer than min_correspondences in any round, a
// residual that is not finite at a round's start, or a non-finite pose or
// cost, `converged` is false, `status` says why, and `pose` is the guess.
//
// Diagnostics: rounds and total solver iterations (counted as Ceres counts
// them: each round's start and its steps), correspondences of the final
// association, inliers among them (final residual norm <= loss_scale:
// inside the loss's quadratic region; for loss none, all), the cost at the
// start of the first round and the end of the last (0.5 sum w rho, in the
// units of the cost).
//
// Contract: no exceptions for any input (failures are statuses). Allocation:
// the association, the CostModel's buffers and the solver live as long as
// the Registration and stop growing once warm; the solver's buffers are of
// fixed size (four rows), so a warm round allocates nothing
// (tests/odometry/registration_alloc_test.cpp).
// Threads: a Registration is not thread-safe.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/association.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/keyframes.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

enum class RegistrationStatus {
  converged,                ///< settled, or the solver stopped on a tolerance
  not_converged,            ///< neither within max_rounds / max_iterations
  no_keyframes,             ///< nothing to register against
  too_few_surface_points,   ///< fewer than min_surface_points in the scan
  too_few_correspondences,  ///< fewer than min_correspondences in a round
  solver_failed,            ///< a residual was not finite at a round's start
  non_finite,               ///< the solution or its cost was NaN / infinite
};

std::string_view to_string(RegistrationStatus status) noexcept;

struct RegistrationResult {
  io::Pose2 pose;  ///< T_{world<-scan}; the guess unless converged
  bool converged = false;
  RegistrationStatus status = RegistrationStatus::no_keyframes;
  int rounds = 0;
  int iterations = 0;
  std::size_t correspondences = 0;
  std::size_t inliers = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

class Registration {
 public:
  Registration();
  ~Registration();
  Registration(Registration&&) noexcept;
  Registration& operator=(Registration&&) noexcept;

  /// Registers `source` (scan frame) against `window` from `guess`.
  RegistrationResult align(std::span<const SurfacePoint> source, const KeyframeWindow& window,
                           const io::Pose2& guess, const RegistrationSettings& settings);

  /// The associations of the last round of the last align().
  std::span<const Correspondence> correspondences() const noexcept;

 private:
  struct Workspace;
  // The steps of one round after associate() (see the file comment).
  void build(std::span<const SurfacePoint> source, const KeyframeWindow& window,
             const RegistrationSettings& settings);
  /// How solve() ended a round: failed (a residual not finite at the
  /// start, or a non-finite pose or cost; result.status says which),
  /// stopped on a tolerance (converged), or at the iteration limit.
  enum class SolveEnd { failed, converged, stopped };
  SolveEnd solve(int round, double* x, RegistrationResult& result,
                 const RegistrationSettings& settings);
  std::size_t count_inliers(const double* x, const RegistrationSettings& settings) const;

  std::vector<Correspondence> matches_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace bfar::odometry
