#include "bfar/eval/trajectory.hpp"

#include <cmath>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::eval {

void validate(const Trajectory& trajectory, std::string_view name) {
  const std::string who(name);
  if (trajectory.has_stamps() && trajectory.stamps_us.size() != trajectory.poses.size())
    throw InputError(who + ": " + std::to_string(trajectory.stamps_us.size()) +
                     " timestamps for " + std::to_string(trajectory.poses.size()) + " poses");
  for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
    const io::Pose2& p = trajectory.poses[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
      throw InputError(who + ": pose " + std::to_string(i) + " is not finite (x = " +
                       number_text(p.x) + ", y = " + number_text(p.y) +
                       ", yaw = " + number_text(p.yaw) + ")");
  }
  for (std::size_t i = 1; i < trajectory.stamps_us.size(); ++i)
    if (trajectory.stamps_us[i] <= trajectory.stamps_us[i - 1])
      throw InputError(who + ": timestamp " + std::to_string(i) + " (" +
                       std::to_string(trajectory.stamps_us[i]) + " us) is not after the previous (" +
                       std::to_string(trajectory.stamps_us[i - 1]) + " us)");
}

void check_paired(std::span<const io::Pose2> estimate, std::span<const io::Pose2> ground_truth,
                  std::string_view what) {
  const std::string who(what);
  if (estimate.size() != ground_truth.size())
    throw InputError(who + ": estimate has " + std::to_string(estimate.size()) +
                     " poses, ground truth " + std::to_string(ground_truth.size()));
  const std::span<const io::Pose2> sides[] = {estimate, ground_truth};
  const char* const names[] = {"estimate", "ground truth"};
  for (int k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < sides[k].size(); ++i) {
      const io::Pose2& p = sides[k][i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
        throw InputError(who + ": " + names[k] + " pose " + std::to_string(i) + " is not finite");
    }
}

std::vector<io::Pose2> relative_to_first(std::span<const io::Pose2> poses) {
  std::vector<io::Pose2> out;
  out.reserve(poses.size());
  if (poses.empty()) return out;
  const io::Pose2 first_inverse = poses.front().inverse();
  for (const io::Pose2& p : poses) out.push_back(first_inverse * p);
  return out;
}

std::vector<io::Pose2> compose_motions(std::span<const io::Pose2> motions,
                                       const io::Pose2& start) {
  std::vector<io::Pose2> out;
  out.reserve(motions.size() + 1);
  out.push_back(start);
  for (const io::Pose2& m : motions) out.push_back(out.back() * m);
  return out;
}

std::vector<double> path_distances(std::span<const io::Pose2> poses) {
  std::vector<double> d(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i)
    d[i] = d[i - 1] + std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
  return d;
}

}  // namespace bfar::eval
