#include "bfar/odometry/association.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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

}  // namespace

double residual_weight(ResidualWeighting weighting, const SurfacePoint& source_world,
                       const SurfacePoint& target) noexcept {
  return weight_of(weighting, source_world.normal, source_world, target);
}

void associate(std::span<const SurfacePoint> source, const KeyframeWindow& window,
               const io::Pose2& pose, double gate, const RegistrationSettings& settings,
               std::vector<Correspondence>& out) {
  out.clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double cos_gate = std::cos(settings.normal_angle_gate_deg * std::numbers::pi / 180.0);
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Keyframe& keyframe = window[k];
    const auto reach =
        static_cast<std::int32_t>(std::ceil(gate / keyframe.grid.cell_size() - 1e-9));
    for (std::size_t i = 0; i < source.size(); ++i) {
      const SurfacePoint& src = source[i];
      const auto [m, n] = moved(src, pose, c, s);
      const NearestGrid::Nearest best = keyframe.grid.find(m, n, gate * gate, cos_gate, reach);
      if (best.index < 0) continue;
      const SurfacePoint& tgt = keyframe.points[static_cast<std::size_t>(best.index)];
      out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k),
                     static_cast<std::uint32_t>(best.index),
                     weight_of(settings.weighting, n, src, tgt)});
    }
  }
}

}  // namespace bfar::odometry
