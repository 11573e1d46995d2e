#include "bfar/eval/evaluation.hpp"

#include <cmath>
#include <vector>

#include "bfar/core/error.hpp"

namespace bfar::eval {

void validate(const EvaluationConfig& config) {
  validate(config.drift);
  if (config.association.max_time_difference_us < 0)
    throw ConfigError("max_time_difference_us",
                      std::to_string(config.association.max_time_difference_us), "must be >= 0");
  if (config.rpe_delta == 0) throw ConfigError("rpe_delta", "0", "must be at least 1 frame");
}

SequenceEvaluation evaluate_sequence(const Trajectory& estimate, const Trajectory& ground_truth,
                                     const EvaluationConfig& config,
                                     const std::string& estimate_name,
                                     const std::string& ground_truth_name) {
  validate(config);
  const AssociatedTrajectories paired =
      associate(estimate, ground_truth, estimate_name, ground_truth_name, config.association);
  const std::span<const io::Pose2> est = paired.estimate.poses;
  const std::span<const io::Pose2> gt = paired.ground_truth.poses;

  SequenceEvaluation out;
  out.estimate_name = estimate_name;
  out.ground_truth_name = ground_truth_name;
  out.frames = est.size();
  out.by_timestamp = paired.by_timestamp;
  out.max_time_difference_us = paired.max_abs_time_difference_us;
  out.drift = kitti_drift(est, gt, config.drift);
  out.length_m = out.drift.path_length_m;
  out.ate = ate_aligned(est, gt);
  out.ate_unaligned = ate_unaligned(est, gt);
  out.rpe = rpe(est, gt, config.rpe_delta);
  return out;
}

SequenceEvaluation evaluate_files(const std::filesystem::path& estimate,
                                  const std::filesystem::path& ground_truth,
                                  std::optional<TrajectoryFormat> format,
                                  const EvaluationConfig& config) {
  validate(config);  // before reading anything
  const auto read = [&](const std::filesystem::path& path) {
    return read_trajectory(path, format ? *format : detect_trajectory_format(path));
  };
  const Trajectory est = read(estimate);
  const Trajectory gt = read(ground_truth);
  return evaluate_sequence(est, gt, config, estimate.string(), ground_truth.string());
}

CombinedEvaluation combine_sequences(std::span<const SequenceEvaluation> sequences) {
  if (sequences.empty()) throw InputError("combine_sequences: no sequences");
  CombinedEvaluation out;
  out.sequences = sequences.size();
  std::vector<SequenceDrift> drifts;
  drifts.reserve(sequences.size());
  double ate2 = 0, ate_unaligned2 = 0, t = 0, t2 = 0, r = 0, r2 = 0;
  for (const SequenceEvaluation& s : sequences) {
    drifts.push_back(s.drift);
    out.frames += s.frames;
    out.length_m += s.length_m;
    for (const double e : s.ate.errors_m) ate2 += e * e;
    for (const double e : s.ate_unaligned.errors_m) ate_unaligned2 += e * e;
    if (!s.rpe) continue;
    out.rpe_pairs += s.rpe->pairs;
    for (const double e : s.rpe->trans_m) t += e, t2 += e * e;
    for (const double e : s.rpe->rot_deg) r += e, r2 += e * e;
  }
  out.drift = combine_drift(drifts);
  const double frames = static_cast<double>(out.frames);
  out.ate_m = std::sqrt(ate2 / frames);
  out.ate_unaligned_m = std::sqrt(ate_unaligned2 / frames);
  if (out.rpe_pairs > 0) {
    const double n = static_cast<double>(out.rpe_pairs);
    out.rpe_trans_mean_m = t / n;
    out.rpe_trans_rmse_m = std::sqrt(t2 / n);
    out.rpe_rot_mean_deg = r / n;
    out.rpe_rot_rmse_deg = std::sqrt(r2 / n);
  }
  return out;
}

}  // namespace bfar::eval
