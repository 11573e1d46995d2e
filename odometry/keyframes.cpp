#include "bfar/odometry/keyframes.hpp"

#include <cmath>
#include <numbers>

namespace bfar::odometry {

KeyframeWindow::KeyframeWindow(std::size_t capacity, double cell_m)
    : slots_(capacity == 0 ? 1 : capacity), cell_m_(cell_m) {}

void KeyframeWindow::add(std::size_t scan_index, std::int64_t stamp_us, const io::Pose2& pose,
                         std::span<const SurfacePoint> points) {
  std::size_t slot = 0;
  if (size_ < slots_.size()) {
    slot = (first_ + size_) % slots_.size();
    ++size_;
  } else {
    slot = first_;  // evict the oldest, reuse its buffers
    first_ = (first_ + 1) % slots_.size();
  }
  Keyframe& k = slots_[slot];
  k.scan_index = scan_index;
  k.stamp_us = stamp_us;
  k.pose = pose;
  k.points.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) k.points[i] = transformed(points[i], pose);
  k.grid.build(k.points, cell_m_);
}

bool keyframe_due(const io::Pose2& last_keyframe, const io::Pose2& current,
                  const KeyframeSettings& settings) noexcept {
  const io::Pose2 motion = io::between(last_keyframe, current);
  const double angle = std::abs(motion.yaw) * 180.0 / std::numbers::pi;
  return motion.translation_norm() >= settings.keyframe_distance_m ||
         angle >= settings.keyframe_angle_deg;
}

}  // namespace bfar::odometry
