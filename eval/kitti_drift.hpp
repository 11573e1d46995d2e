// KITTI odometry drift (Geiger et al. 2012, the KITTI devkit's
// evaluate_odometry), in SE(2), per sequence and across sequences.
//
// Definition (docs/architecture.md, *Evaluation*), exactly the devkit's:
//   d_i = distance travelled along the ground truth up to frame i;
//   for every start frame f = 0, step, 2·step, ... and every length L:
//     l = the first frame with d_l > d_f + L (the devkit's
//         lastFrameFromSegmentLength; no such frame: the pair is skipped);
//     E = (P_est,f^-1 P_est,l)^-1 (P_gt,f^-1 P_gt,l)        (error pose)
//     t_err = |t(E)| / L,  r_err = |yaw(E)| / L               (the devkit
//         divides by the nominal L, not by d_l - d_f, and its rotation error
//         angle acos((tr R - 1)/2) is |yaw| in 2-D).
//   Reported as % (100·t_err) and °/100 m (r_err·180/π·100).
// A sequence's drift is the mean over all its (f, L) pairs; per_length
// averages the pairs of one L. A sequence shorter than the shortest length
// has no pair: its values are std::nullopt, never 0.
// Across sequences two averages exist and both are given: `pooled` averages
// all pairs of all sequences together (the KITTI devkit, which weights long
// sequences more), `mean_of_sequences` averages the per-sequence values of
// the sequences that have one (CFEAR's and pyboreas' tables).
//
// Errors: ConfigError for an invalid DriftConfig (step < 1, lengths empty,
// non-positive, non-finite or not strictly increasing); InputError for
// estimate/ground truth of different sizes or non-finite poses, and for
// combining sequences evaluated with different lengths. Thread-safe.
// Cost: O(n/step · |lengths| · log n).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "bfar/io/pose2.hpp"

namespace bfar::eval {

struct DriftConfig {
  /// Segment lengths L along the ground-truth path, metres, strictly increasing.
  /// Short simulated sequences use shorter ones, e.g. 10, 20, ..., 80.
  std::vector<double> lengths_m{100, 200, 300, 400, 500, 600, 700, 800};
  int step = 10;  ///< frames between segment starts (the devkit's 10; pyboreas uses 4 in 2-D)
};

/// Throws ConfigError("step" | "lengths_m", value, reason).
void validate(const DriftConfig& config);

/// One (start, length) pair.
struct SegmentError {
  std::size_t first = 0, last = 0;  ///< frames f and l
  double length_m = 0.0;            ///< the nominal L
  double trans_err = 0.0;           ///< |t(E)| / L (a ratio, 0.01 = 1 %)
  double rot_err = 0.0;             ///< |yaw(E)| / L, rad/m
};

/// Averages over a set of pairs; nullopt when there are none.
struct DriftStats {
  std::size_t segments = 0;
  std::optional<double> trans_err_pct;         ///< mean 100·t_err, %
  std::optional<double> rot_err_deg_per_100m;  ///< mean r_err, °/100 m
};

struct LengthDrift {
  double length_m = 0.0;
  DriftStats stats;
};

struct SequenceDrift {
  DriftStats overall;                   ///< all pairs of the sequence
  std::vector<LengthDrift> per_length;  ///< one per configured length, in order
  std::vector<SegmentError> segments;   ///< every pair, by start then length
  double path_length_m = 0.0;           ///< ground-truth distance travelled
};

/// The drift of one sequence; estimate[i] and ground_truth[i] are the same
/// frame (see association.hpp), absolute poses in any world frames.
SequenceDrift kitti_drift(std::span<const io::Pose2> estimate,
                          std::span<const io::Pose2> ground_truth,
                          const DriftConfig& config = {});

/// Averages of the pairs in `segments` (units as in DriftStats).
DriftStats drift_stats(std::span<const SegmentError> segments);

struct CombinedDrift {
  DriftStats pooled;                    ///< every pair of every sequence (KITTI devkit)
  std::vector<LengthDrift> per_length;  ///< pooled per length
  /// Mean of the per-sequence values over the sequences that have one (CFEAR,
  /// pyboreas); its `segments` is the number of pairs of those sequences.
  DriftStats mean_of_sequences;
  std::size_t sequences = 0;             ///< all sequences combined
  std::size_t sequences_with_value = 0;  ///< those with at least one pair
};

/// Combines sequences evaluated with the same lengths (InputError otherwise).
CombinedDrift combine_drift(std::span<const SequenceDrift> sequences);

}  // namespace bfar::eval
