#include "bfar/eval/association.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

std::string us_text(std::int64_t us) { return std::to_string(us) + " us"; }

/// Index of the element of sorted `stamps` nearest to `t` (the earlier one on a tie).
std::size_t nearest(const std::vector<std::int64_t>& stamps, std::int64_t t) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  if (it == stamps.begin()) return 0;
  if (it == stamps.end()) return stamps.size() - 1;
  const auto before = it - 1;
  // Differences as unsigned magnitudes of (sorted) neighbours: no overflow.
  const auto gap_after = static_cast<std::uint64_t>(*it) - static_cast<std::uint64_t>(t);
  const auto gap_before = static_cast<std::uint64_t>(t) - static_cast<std::uint64_t>(*before);
  return static_cast<std::size_t>((gap_before <= gap_after ? before : it) - stamps.begin());
}

}  // namespace

AssociatedTrajectories associate(const Trajectory& estimate, const Trajectory& ground_truth,
                                 const std::string& estimate_name,
                                 const std::string& ground_truth_name,
                                 const AssociationConfig& config) {
  if (config.max_time_difference_us < 0)
    throw ConfigError("max_time_difference_us", std::to_string(config.max_time_difference_us),
                      "must be >= 0");
  validate(estimate, "estimate " + estimate_name);
  validate(ground_truth, "ground truth " + ground_truth_name);
  if (estimate.empty()) throw InputError("estimate " + estimate_name + " has no poses");
  if (ground_truth.empty())
    throw InputError("ground truth " + ground_truth_name + " has no poses");

  AssociatedTrajectories out;
  out.estimate = estimate;
  if (!estimate.has_stamps() || !ground_truth.has_stamps()) {
    if (estimate.size() != ground_truth.size())
      throw InputError("estimate " + estimate_name + " has " + std::to_string(estimate.size()) +
                       " poses, ground truth " + ground_truth_name + " has " +
                       std::to_string(ground_truth.size()) +
                       " (trajectories without timestamps are matched pose by pose)");
    out.ground_truth = ground_truth;
    return out;
  }

  out.by_timestamp = true;
  out.ground_truth.stamps_us.reserve(estimate.size());
  out.ground_truth.poses.reserve(estimate.size());
  const std::vector<std::int64_t>& gt = ground_truth.stamps_us;
  std::size_t previous = std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const std::int64_t t = estimate.stamps_us[i];
    const std::size_t j = nearest(gt, t);
    const std::uint64_t gap = t >= gt[j] ? static_cast<std::uint64_t>(t) - static_cast<std::uint64_t>(gt[j])
                                         : static_cast<std::uint64_t>(gt[j]) - static_cast<std::uint64_t>(t);
    if (gap > static_cast<std::uint64_t>(config.max_time_difference_us))
      throw InputError("ground truth " + ground_truth_name + " has no pose within " +
                       us_text(config.max_time_difference_us) + " of estimate " + estimate_name +
                       " pose " + std::to_string(i) + " (t = " + us_text(t) +
                       "); the ground truth covers " + us_text(gt.front()) + " .. " +
                       us_text(gt.back()) + " with " + std::to_string(gt.size()) + " poses" +
                       (t < gt.front() || t > gt.back() ? ": it is shorter than the estimate"
                                                        : ""));
    if (j == previous)
      throw InputError("estimate " + estimate_name + " poses " + std::to_string(i - 1) + " and " +
                       std::to_string(i) + " both pair with ground-truth pose " +
                       std::to_string(j) + " (t = " + us_text(gt[j]) +
                       "): the time tolerance is too wide");
    previous = j;
    out.max_abs_time_difference_us =
        std::max(out.max_abs_time_difference_us, static_cast<std::int64_t>(gap));
    out.ground_truth.stamps_us.push_back(gt[j]);
    out.ground_truth.poses.push_back(ground_truth.poses[j]);
  }
  return out;
}

}  // namespace bfar::eval
