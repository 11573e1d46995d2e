// One-to-many registration of a scan's surface points against the keyframe
// window with Ceres (CFEAR §III-D; docs/architecture.md, *Data flow*).
//
// Round k (k = 0 .. max_rounds-1), from the current estimate T = T_{world<-scan},
// in four steps:
//  1. associate (association.hpp): every source surface point i, moved by
//     T (mean R mu_i + t, normal R n_i), is matched in EVERY keyframe of the
//     window to the nearest target j with |R mu_i + t - q_j| <= D and
//     R n_i . n_j >= cos(normal gate), through the keyframe's NearestGrid;
//     D = association_distance_m, times coarse_association_factor in round
//     0 (coarse to fine).
//  2. build: the Ceres problem of min_T sum_ij w_ij rho(|r_ij(T)|^2) as ONE
//     residual block over all correspondences in association order, with
//     the configured cost (its CostModel, cost_model.hpp, which applies the
//     loss and residual weights w_ij per correspondence exactly as Ceres
//     applies a LossFunction per block: the same problem, bit for bit, as
//     one block per correspondence, at a fraction of the bookkeeping).
//  3. solve: a few Levenberg-Marquardt iterations (DENSE_QR on the
//     rows x 3 Jacobian, one thread: deterministic; stopping when the cost
//     changes by less than solver_function_tolerance). Stop when a fine
//     round (one with D unscaled) moved T by less than round_tolerance_m
//     and round_tolerance_rad: the associations are a fixed point.
//  4. evaluate (after the last round): the inliers of the final association.
// The result has converged when the rounds settled as in 3, or when Ceres
// reported CONVERGENCE in the last round. Otherwise, or with fewer than
// min_correspondences in any round, a Ceres failure, or a non-finite pose,
// `converged` is false, `status` says why, and `pose` is the initial guess.
//
// Diagnostics: rounds and total Ceres iterations, correspondences of the
// final association, inliers among them (final residual norm <=
// loss_scale: inside the loss's quadratic region; for loss none, all),
// Ceres' initial cost of the first round and final cost of the last (0.5
// sum w rho, in the units of the cost).
//
// Contract: no exceptions for any input (failures are statuses). Allocation:
// the association, the residual block's buffers and the ceres::Problem
// (one parameter block, one residual block) live as long as the
// Registration and stop growing once warm; what remains per round is
// ceres::Solve's own (its program copy, evaluator and linear solver: a
// count independent of the number of correspondences, tests/odometry/
// registration_alloc_test.cpp). Threads: a Registration is not thread-safe.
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
  converged,                ///< settled or Ceres CONVERGENCE
  not_converged,            ///< neither within max_rounds / max_iterations
  no_keyframes,             ///< nothing to register against
  too_few_surface_points,   ///< fewer than min_surface_points in the scan
  too_few_correspondences,  ///< fewer than min_correspondences in a round
  solver_failed,            ///< Ceres returned FAILURE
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
  /// How solve() ended a round: Ceres failed (FAILURE, or a non-finite
  /// pose or cost; result.status says which), reported CONVERGENCE, or
  /// stopped otherwise (iteration limit).
  enum class SolveEnd { failed, converged, stopped };
  SolveEnd solve(int round, double* x, RegistrationResult& result);
  std::size_t count_inliers(const double* x, const RegistrationSettings& settings) const;

  std::vector<Correspondence> matches_;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace bfar::odometry
