// The keyframe policy (1.5 m or 5 deg) and the sliding window.
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "bfar/odometry/keyframes.hpp"
#include "../test_units.hpp"

namespace bfar::odometry {
namespace {

using bfar::test::kRadPerDeg;
// CFEAR's policy, the defaults: 1.5 m or 5 deg.
constexpr KeyframeSettings kPolicy{.keyframe_distance_m = 1.5, .keyframe_angle_deg = 5.0};

TEST(Keyframes, DueAfterDistanceOrAngle) {
  const io::Pose2 last{10.0, 5.0, 0.3};
  auto at = [&](double forward, double turn) { return last * io::Pose2{forward, 0.0, turn}; };
  EXPECT_FALSE(keyframe_due(last, at(1.49, 0.0), kPolicy));
  EXPECT_TRUE(keyframe_due(last, at(1.5, 0.0), kPolicy));
  EXPECT_TRUE(keyframe_due(last, at(-1.6, 0.0), kPolicy));  // reversing counts
  EXPECT_FALSE(keyframe_due(last, at(0.2, 4.9 * kRadPerDeg), kPolicy));
  EXPECT_TRUE(keyframe_due(last, at(0.2, 5.01 * kRadPerDeg), kPolicy));
  EXPECT_TRUE(keyframe_due(last, at(0.0, -6.0 * kRadPerDeg), kPolicy));
  EXPECT_FALSE(keyframe_due(last, last, kPolicy));
}

TEST(Keyframes, WindowKeepsTheLastSInWorldFrame) {
  KeyframeWindow window(3, 3.0);
  EXPECT_TRUE(window.empty());
  SurfacePoint p;
  p.mean = Eigen::Vector2d(1.0, 0.0);
  p.normal = Eigen::Vector2d(-1.0, 0.0);
  const std::vector<SurfacePoint> points{p};
  for (std::size_t i = 0; i < 5; ++i) {
    window.add(i, static_cast<std::int64_t>(100 * i), io::Pose2{static_cast<double>(i), 0.0, std::numbers::pi / 2},
               points);
  }
  ASSERT_EQ(window.size(), 3u);
  EXPECT_EQ(window.capacity(), 3u);
  EXPECT_EQ(window[0].scan_index, 2u);
  EXPECT_EQ(window[2].scan_index, 4u);
  EXPECT_EQ(window.latest().stamp_us, 400);
  // (1, 0) turned by 90 deg and moved by (4, 0): (4, 1); normal (0, -1).
  EXPECT_NEAR(window.latest().points[0].mean.x(), 4.0, 1e-12);
  EXPECT_NEAR(window.latest().points[0].mean.y(), 1.0, 1e-12);
  EXPECT_NEAR(window.latest().points[0].normal.y(), -1.0, 1e-12);
  // Its grid finds it from within the gate, with a normal that agrees.
  const NearestGrid& grid = window.latest().grid;
  EXPECT_EQ(grid.size(), 1u);
  EXPECT_EQ(grid.find({5.0, 2.5}, {0.0, -1.0}, 9.0, 0.9, 1).index, 0);
  EXPECT_EQ(grid.find({5.0, 2.5}, {0.0, 1.0}, 9.0, 0.9, 1).index, -1);   // normal
  EXPECT_EQ(grid.find({4.0, 4.1}, {0.0, -1.0}, 9.0, 0.9, 1).index, -1);  // 3.1 m away
  window.clear();
  EXPECT_TRUE(window.empty());
}

}  // namespace
}  // namespace bfar::odometry
