// The registration tests' scene: the corner world (surface_test_support.hpp)
// seen from three keyframe poses near the origin (independent samples and
// noise each) and once more from `truth` as the source scan. Three
// keyframes because P2P between surface-point means carries the
// quantization of each keyframe's sampling grid, ~0.3 deg with one.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/keyframes.hpp"
#include "bfar/odometry/surface_points.hpp"
#include "surface_test_support.hpp"

namespace bfar::odometry::test {

struct RegistrationScene {
  KeyframeWindow window{3, 3.0};
  std::vector<SurfacePoint> source;
};

/// Fills `scene` (fatal gtest failures if the world yields too few points).
inline void make_registration_scene(const io::Pose2& truth, RegistrationScene& scene) {
  const auto world = corner_world();
  SurfaceSettings surface;
  surface.grid_resolution_m = 3.0;
  SurfaceExtractor extractor;
  std::vector<SurfacePoint> target;
  for (int k = 0; k < 3; ++k) {
    const io::Pose2 at{-1.0 + k, 0.3 * k, 0.01 * k};
    extractor.extract(sample_world(world, at, 15.0, 0.03, 11 + 7 * k), surface, target);
    ASSERT_GT(target.size(), 40u);
    scene.window.add(k, k, at, target);
  }
  extractor.extract(sample_world(world, truth, 15.0, 0.03, 12), surface, scene.source);
  ASSERT_GT(scene.source.size(), 40u);
}

}  // namespace bfar::odometry::test
