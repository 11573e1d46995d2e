#include "bfar/eval/kitti_drift.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "bfar/eval/trajectory.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

constexpr double kRadPerMToDegPer100m = 180.0 / std::numbers::pi * 100.0;

std::string lengths_text(const std::vector<double>& lengths) {
  std::string text;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    if (i > 0) text += ',';
    text += number_text(lengths[i]);
  }
  return text;
}

}  // namespace

void validate(const DriftConfig& config) {
  if (config.step < 1)
    throw ConfigError("step", std::to_string(config.step), "must be at least 1 frame");
  if (config.lengths_m.empty())
    throw ConfigError("lengths_m", "(none)", "at least one segment length is needed");
  for (std::size_t i = 0; i < config.lengths_m.size(); ++i) {
    const double length = config.lengths_m[i];
    if (!std::isfinite(length) || length <= 0.0)
      throw ConfigError("lengths_m", lengths_text(config.lengths_m),
                        "lengths must be positive and finite (got " + number_text(length) + ")");
    if (i > 0 && length <= config.lengths_m[i - 1])
      throw ConfigError("lengths_m", lengths_text(config.lengths_m),
                        "lengths must be strictly increasing");
  }
}

DriftStats drift_stats(std::span<const SegmentError> segments) {
  DriftStats stats;
  stats.segments = segments.size();
  if (segments.empty()) return stats;
  double t = 0.0, r = 0.0;
  for (const SegmentError& s : segments) {
    t += s.trans_err;
    r += s.rot_err;
  }
  const double n = static_cast<double>(segments.size());
  stats.trans_err_pct = 100.0 * t / n;
  stats.rot_err_deg_per_100m = kRadPerMToDegPer100m * r / n;
  return stats;
}

SequenceDrift kitti_drift(std::span<const io::Pose2> estimate,
                          std::span<const io::Pose2> ground_truth, const DriftConfig& config) {
  validate(config);
  check_paired(estimate, ground_truth, "kitti_drift");

  SequenceDrift out;
  const std::vector<double> dist = path_distances(ground_truth);
  out.path_length_m = dist.empty() ? 0.0 : dist.back();
  const std::size_t n = dist.size();
  const auto step = static_cast<std::size_t>(config.step);
  for (std::size_t first = 0; first < n; first += step) {
    for (const double length : config.lengths_m) {
      // The first frame strictly beyond d_f + L (dist is non-decreasing).
      const auto it = std::upper_bound(dist.begin() + static_cast<std::ptrdiff_t>(first),
                                       dist.end(), dist[first] + length);
      if (it == dist.end()) continue;
      const auto last = static_cast<std::size_t>(it - dist.begin());
      const io::Pose2 delta_gt = io::between(ground_truth[first], ground_truth[last]);
      const io::Pose2 delta_est = io::between(estimate[first], estimate[last]);
      const io::Pose2 error = delta_est.inverse() * delta_gt;
      out.segments.push_back({first, last, length, error.translation_norm() / length,
                              std::abs(io::wrap_angle(error.yaw)) / length});
    }
  }
  out.overall = drift_stats(out.segments);
  std::vector<SegmentError> of_length;
  for (const double length : config.lengths_m) {
    of_length.clear();
    for (const SegmentError& s : out.segments)
      if (s.length_m == length) of_length.push_back(s);
    out.per_length.push_back({length, drift_stats(of_length)});
  }
  return out;
}

CombinedDrift combine_drift(std::span<const SequenceDrift> sequences) {
  CombinedDrift out;
  out.sequences = sequences.size();
  std::vector<SegmentError> all;
  double t_sum = 0.0, r_sum = 0.0;
  for (std::size_t k = 0; k < sequences.size(); ++k) {
    const SequenceDrift& s = sequences[k];
    if (k > 0) {
      const auto& a = sequences[0].per_length;
      const bool same =
          a.size() == s.per_length.size() &&
          std::equal(a.begin(), a.end(), s.per_length.begin(),
                     [](const LengthDrift& x, const LengthDrift& y) { return x.length_m == y.length_m; });
      if (!same)
        throw InputError("combine_drift: sequence " + std::to_string(k) +
                         " was evaluated with other segment lengths than sequence 0");
    }
    all.insert(all.end(), s.segments.begin(), s.segments.end());
    if (s.overall.trans_err_pct) {
      ++out.sequences_with_value;
      out.mean_of_sequences.segments += s.overall.segments;
      t_sum += *s.overall.trans_err_pct;
      r_sum += *s.overall.rot_err_deg_per_100m;
    }
  }
  out.pooled = drift_stats(all);
  if (out.sequences_with_value > 0) {
    const double m = static_cast<double>(out.sequences_with_value);
    out.mean_of_sequences.trans_err_pct = t_sum / m;
    out.mean_of_sequences.rot_err_deg_per_100m = r_sum / m;
  }
  if (!sequences.empty()) {
    std::vector<SegmentError> of_length;
    for (const LengthDrift& l : sequences[0].per_length) {
      of_length.clear();
      for (const SegmentError& s : all)
        if (s.length_m == l.length_m) of_length.push_back(s);
      out.per_length.push_back({l.length_m, drift_stats(of_length)});
    }
  }
  return out;
}

}  // namespace bfar::eval
