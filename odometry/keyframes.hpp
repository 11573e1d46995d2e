// Keyframes: the sliding window of the last s keyframes a scan is
// registered against (CFEAR's one-to-many registration, §III-D), and the
// policy that decides when the current scan becomes one (1.5 m or 5 deg
// since the last keyframe, CFEAR §III-E).
//
// A keyframe stores its surface points in the world frame (moved by its
// pose once, when added) and a NearestGrid of their means and normals, so
// association is a fixed-radius nearest search.
//
// Contract: no errors. Allocation: add() reuses the storage of the keyframe
// it evicts, so a full window of keyframes of similar size stops
// allocating. Threads: const access may be shared; add()/clear() need
// exclusive access.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/nearest_grid.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

struct Keyframe {
  std::size_t scan_index = 0;
  std::int64_t stamp_us = 0;
  io::Pose2 pose;                     ///< T_{world<-keyframe}
  std::vector<SurfacePoint> points;   ///< world frame
  NearestGrid grid;                   ///< of points (index i = points[i])
};

class KeyframeWindow {
 public:
  /// Holds up to `capacity` (>= 1) keyframes, indexed with cells of `cell_m`.
  KeyframeWindow(std::size_t capacity, double cell_m);

  /// Adds a keyframe from `points` in the scan frame at `pose`; evicts the
  /// oldest when full.
  void add(std::size_t scan_index, std::int64_t stamp_us, const io::Pose2& pose,
           std::span<const SurfacePoint> points);
  void clear() noexcept { size_ = 0; }

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return slots_.size(); }
  bool empty() const noexcept { return size_ == 0; }
  /// i = 0 is the oldest, size() - 1 the latest.
  const Keyframe& operator[](std::size_t i) const noexcept {
    return slots_[(first_ + i) % slots_.size()];
  }
  const Keyframe& latest() const noexcept { return (*this)[size_ - 1]; }

 private:
  std::vector<Keyframe> slots_;
  std::size_t first_ = 0;
  std::size_t size_ = 0;
  double cell_m_;
};

/// True when `current` is at least settings.keyframe_distance_m or
/// settings.keyframe_angle_deg away from `last_keyframe` (both T_{world<-.}).
bool keyframe_due(const io::Pose2& last_keyframe, const io::Pose2& current,
                  const KeyframeSettings& settings) noexcept;

}  // namespace bfar::odometry
