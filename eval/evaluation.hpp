// One call that evaluates an estimated trajectory against its ground truth
// with every metric of this folder (docs/architecture.md, *Evaluation*), and the combination of
// several sequences: what `bfar eval`, `bfar odometry` and the grid search report.
//
// evaluate_sequence: associate (association.hpp) -> KITTI drift
// (kitti_drift.hpp) -> ATE aligned and unaligned (ate.hpp) -> RPE
// (rpe.hpp). combine_sequences: drift both pooled and as a mean of sequences
// (kitti_drift.hpp); ATE and RPE pooled over all frames (an RMSE over every
// frame of every sequence, each sequence aligned on its own).
//
// Errors: ConfigError for an invalid EvaluationConfig (validated before any
// work), InputError for trajectories that cannot be paired, IoError from the
// readers. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "bfar/eval/association.hpp"
#include "bfar/eval/ate.hpp"
#include "bfar/eval/kitti_drift.hpp"
#include "bfar/eval/rpe.hpp"
#include "bfar/eval/trajectory.hpp"
#include "bfar/eval/trajectory_io.hpp"

namespace bfar::eval {

struct EvaluationConfig {
  DriftConfig drift;
  AssociationConfig association;
  std::size_t rpe_delta = 1;  ///< frames between the two poses of an RPE pair
};

/// Throws ConfigError naming the field ("step", "lengths_m",
/// "max_time_difference_us", "rpe_delta").
void validate(const EvaluationConfig& config);

struct SequenceEvaluation {
  std::string estimate_name, ground_truth_name;
  std::size_t frames = 0;         ///< paired frames (= poses of the estimate)
  bool by_timestamp = false;      ///< paired by time (else by index)
  std::int64_t max_time_difference_us = 0;
  double length_m = 0.0;          ///< ground-truth distance over the paired frames
  SequenceDrift drift;
  AteResult ate;                  ///< after the SE(2) least-squares alignment
  AteResult ate_unaligned;        ///< both relative to their first pose
  std::optional<RpeResult> rpe;   ///< nullopt with fewer than rpe_delta + 1 frames
};

SequenceEvaluation evaluate_sequence(const Trajectory& estimate, const Trajectory& ground_truth,
                                     const EvaluationConfig& config = {},
                                     const std::string& estimate_name = "estimate",
                                     const std::string& ground_truth_name = "ground truth");

/// Reads both files (format: nullopt = detect_trajectory_format for each)
/// and evaluates them; the paths name the trajectories in errors.
SequenceEvaluation evaluate_files(const std::filesystem::path& estimate,
                                  const std::filesystem::path& ground_truth,
                                  std::optional<TrajectoryFormat> format,
                                  const EvaluationConfig& config = {});

struct CombinedEvaluation {
  CombinedDrift drift;
  std::size_t sequences = 0, frames = 0;
  double length_m = 0.0;
  double ate_m = 0.0;             ///< RMSE over every frame of every sequence (aligned)
  double ate_unaligned_m = 0.0;
  std::size_t rpe_pairs = 0;
  std::optional<double> rpe_trans_rmse_m, rpe_rot_rmse_deg;  ///< over every pair
  std::optional<double> rpe_trans_mean_m, rpe_rot_mean_deg;
};

/// Combines sequences evaluated with the same DriftConfig lengths (InputError
/// otherwise, or if `sequences` is empty).
CombinedEvaluation combine_sequences(std::span<const SequenceEvaluation> sequences);

}  // namespace bfar::eval
