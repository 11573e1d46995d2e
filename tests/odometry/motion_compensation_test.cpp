// Motion compensation on skewed scans: exact on constructed features, and on
// a rendered scan taken while driving fast through a turn.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "bfar/odometry/motion_compensation.hpp"
#include "synthetic_radar.hpp"

namespace bfar::odometry {
namespace {

TEST(MotionCompensation, UndoesTheSkewOfAConstantTwistExactly) {
  // 10 m/s, 0.5 rad/s; the stamp is mid-sweep so offsets have both signs.
  const test::Trajectory trajectory{{{10.0, 10.0, 0.5}}};
  const double period = 0.25, stamp = 0.125;
  const io::Pose2 at_stamp = trajectory.pose(stamp);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  FrameFeatures f;
  f.timed = true;
  f.azimuth_dt_s.resize(400);
  std::vector<std::pair<double, double>> expected;
  for (std::uint32_t a = 0; a < 400; ++a) {
    const double t = period * a / 400.0;
    f.azimuth_dt_s[a] = t - stamp;
    for (int k = 0; k < 3; ++k) {
      const double wx = u(rng), wy = u(rng);
      RadarPoint p;
      trajectory.pose(t).inverse().apply(wx, wy, p.x, p.y);  // seen at its own time
      p.azimuth = a;
      p.intensity = 70.0f + static_cast<float>(k);
      f.points.push_back(p);
      double ex = 0.0, ey = 0.0;
      at_stamp.inverse().apply(wx, wy, ex, ey);  // where it is at the stamp
      expected.emplace_back(ex, ey);
    }
  }
  std::vector<RadarPoint> out;
  compensate_motion(f, Twist2{10.0, 0.0, 0.5}, out);
  ASSERT_EQ(out.size(), f.points.size());
  double worst = 0.0, skew = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    worst = std::max(worst, std::hypot(out[i].x - expected[i].first, out[i].y - expected[i].second));
    skew = std::max(skew, std::hypot(f.points[i].x - expected[i].first,
                                     f.points[i].y - expected[i].second));
    EXPECT_EQ(out[i].azimuth, f.points[i].azimuth);
    EXPECT_EQ(out[i].intensity, f.points[i].intensity);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(skew, 1.0);  // the uncompensated points are metres off

  // Zero velocity or untimed features: unchanged.
  compensate_motion(f, Twist2{}, out);
  EXPECT_EQ(out[17].x, f.points[17].x);
  f.timed = false;
  compensate_motion(f, Twist2{10.0, 0.0, 0.5}, out);
  EXPECT_EQ(out[17].y, f.points[17].y);
}

double distance_to_walls(const test::World& world, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& w : world.walls) {
    const double ex = w.bx - w.ax, ey = w.by - w.ay;
    const double t = std::clamp(((x - w.ax) * ex + (y - w.ay) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    best = std::min(best, std::hypot(x - w.ax - t * ex, y - w.ay - t * ey));
  }
  for (const auto& d : world.discs) best = std::min(best, std::abs(std::hypot(x - d.cx, y - d.cy) - d.radius));
  return best;
}

TEST(MotionCompensation, PutsARenderedSkewedScanBackOnItsWalls) {
  const test::World world = test::make_street(120.0, 21);
  const test::Trajectory trajectory{{{10.0, 15.0, 0.4}}};  // 15 m/s in a turn
  test::RadarModel model;
  std::mt19937 rng(8);
  const ScanU8 scan = test::render(world, trajectory, 0.0, model, rng);
  const double stamp_s = 0.125;
  FeatureExtractor extractor(preset("cfear3").features);
  FrameFeatures f;
  extractor.extract(scan.view(), static_cast<std::int64_t>(stamp_s * 1e6), f);
  ASSERT_TRUE(f.timed);
  ASSERT_GT(f.points.size(), 1000u);
  std::vector<RadarPoint> out;
  compensate_motion(f, Twist2{15.0, 0.0, 0.4}, out);
  // Points in the world: by the pose at the stamp (compensated) or as if the
  // whole sweep had been taken there (raw).
  const io::Pose2 at_stamp = trajectory.pose(stamp_s);
  auto median_error = [&](const std::vector<RadarPoint>& points) {
    std::vector<double> d;
    for (const RadarPoint& p : points) {
      double wx = 0.0, wy = 0.0;
      at_stamp.apply(p.x, p.y, wx, wy);
      d.push_back(distance_to_walls(world, wx, wy));
    }
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return d[d.size() / 2];
  };
  const double raw = median_error(f.points);
  const double compensated = median_error(out);
  EXPECT_LT(compensated, 0.05);  // the returns' own spread (+-2 bins) and range quantization
  EXPECT_GT(raw, 10.0 * compensated);  // measured: 0.93 m raw, 0.03 m compensated
}

}  // namespace
}  // namespace bfar::odometry
