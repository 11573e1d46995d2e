// Association, step 1 of a registration round (registration.hpp): every
// source surface point i, moved by the pose T (mean R mu_i + t, normal
// R n_i), is matched in EVERY keyframe of the window to the nearest target
// j with |R mu_i + t - q_j| <= gate and R n_i . n_j >= cos(normal gate);
// ties go to the lower target index. The result is that argmin whatever
// order the candidates are visited in; the keyframe's NearestGrid
// (nearest_grid.hpp) reads the grid rows within reach of the moved point,
// its own first, and skips every row that cannot hold a point nearer than
// the best so far.
//
// Contract: no errors; points must be finite. Allocation: `out` keeps its
// capacity (none once it has held as many correspondences). Threads: pure
// apart from `out`.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/keyframes.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

/// One association: source point, keyframe (0 = oldest) and target point.
struct Correspondence {
  std::uint32_t source = 0;
  std::uint32_t keyframe = 0;
  std::uint32_t target = 0;
  double weight = 1.0;
};

/// A source point's mean and normal moved by a pose whose rotation is
/// (c, s) = (cos yaw, sin yaw): R mu + t and R n, the expressions
/// association matches with (inline: it runs for every point and round).
struct MovedPoint {
  Eigen::Vector2d mean;
  Eigen::Vector2d normal;
};
inline MovedPoint moved(const SurfacePoint& p, const io::Pose2& pose, double c, double s) noexcept {
  return {{c * p.mean.x() - s * p.mean.y() + pose.x, s * p.mean.x() + c * p.mean.y() + pose.y},
          {c * p.normal.x() - s * p.normal.y(), s * p.normal.x() + c * p.normal.y()}};
}

/// The residual weight w_ij of a source point (already moved into the world
/// frame) and a target, for `weighting` (see config.hpp).
double residual_weight(ResidualWeighting weighting, const SurfacePoint& source_world,
                       const SurfacePoint& target) noexcept;

/// The correspondences of `source` (scan frame) at `pose` within `gate`
/// metres, keyframe by keyframe and source point by source point, into `out`.
void associate(std::span<const SurfacePoint> source, const KeyframeWindow& window,
               const io::Pose2& pose, double gate, const RegistrationSettings& settings,
               std::vector<Correspondence>& out);

}  // namespace bfar::odometry
