// Oriented surface points on known geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "bfar/odometry/surface_points.hpp"
#include "surface_test_support.hpp"

namespace bfar::odometry {
namespace {

std::vector<RadarPoint> wall_y10(double sigma, std::uint32_t seed) {
  return test::sample_world({{-20.0, 10.0, 20.0, 10.0}}, io::Pose2{}, 20.0, sigma, seed);
}

TEST(SurfacePoints, AWallGivesNormalsTowardsTheSensorOnePerCell) {
  const auto points = wall_y10(0.03, 1);
  SurfaceSettings settings;  // r = 3, f = 1, at least 6 points
  settings.intensity_weighting = false;
  SurfaceExtractor extractor;
  std::vector<SurfacePoint> out;
  extractor.extract(points, settings, out);
  // One surface point per occupied 3 m cell: x in [-20, 20] and y = 10 lie
  // in cells ix = -7 .. 6 and iy = 3 (a few noisy points may reach iy = 2).
  std::set<std::pair<int, int>> cells;
  for (const RadarPoint& p : points) {
    cells.insert({static_cast<int>(std::floor(p.x / 3.0)), static_cast<int>(std::floor(p.y / 3.0))});
  }
  EXPECT_GE(out.size(), 14u);
  EXPECT_LE(out.size(), cells.size());
  for (const SurfacePoint& sp : out) {
    EXPECT_NEAR(sp.normal.x(), 0.0, 0.05);
    EXPECT_NEAR(sp.normal.y(), -1.0, 1e-3);  // towards the origin, below the wall
    EXPECT_NEAR(sp.mean.y(), 10.0, 0.02);
    EXPECT_GE(sp.count, 6);
    EXPECT_GT(sp.planarity, 0.99);
    EXPECT_EQ(sp.sqrt_info(1, 0), 0.0);
    // Across the wall the spread is the noise, along it up to the radius.
    EXPECT_NEAR(sp.covariance(1, 1), 0.03 * 0.03, 0.5 * 0.03 * 0.03);
  }
  // Denser sampling grid (f = 2): about twice as many.
  settings.resample_factor = 2.0;
  std::vector<SurfacePoint> dense;
  extractor.extract(points, settings, dense);
  EXPECT_GE(dense.size(), 2 * out.size() - 3);
}

TEST(SurfacePoints, IllConditionedAndSparseNeighbourhoodsAreRejected) {
  SurfaceExtractor extractor;
  std::vector<SurfacePoint> out;
  // A perfect line: lambda_min = 0, the covariance cannot be inverted.
  extractor.extract(wall_y10(0.0, 2), SurfaceSettings{}, out);
  EXPECT_TRUE(out.empty());
  // All points in one spot: lambda_max = 0.
  std::vector<RadarPoint> spot(20, RadarPoint{5.0, 5.0, 80.0f, 0});
  extractor.extract(spot, SurfaceSettings{}, out);
  EXPECT_TRUE(out.empty());
  // Five points only (fewer than min_points_per_cell = 6).
  std::vector<RadarPoint> few;
  for (int i = 0; i < 5; ++i) few.push_back({1.0 + 0.1 * i, 2.0 + 0.05 * i * i, 80.0f, 0});
  extractor.extract(few, SurfaceSettings{}, out);
  EXPECT_TRUE(out.empty());
  SurfaceSettings five;
  five.min_points_per_cell = 5;
  extractor.extract(few, five, out);
  EXPECT_EQ(out.size(), 1u);
  extractor.extract({}, SurfaceSettings{}, out);
  EXPECT_TRUE(out.empty());
}

TEST(SurfacePoints, IntensityWeightsTheMeanAndCovariance) {
  // Two parallel rows 0.2 m apart in one neighbourhood; the far row is 3x brighter.
  std::vector<RadarPoint> points;
  for (int i = 0; i < 10; ++i) {
    points.push_back({0.1 * i, 10.0, 30.0f, 0});
    points.push_back({0.1 * i + 0.05, 10.2, 90.0f, 0});
  }
  SurfaceExtractor extractor;
  std::vector<SurfacePoint> out;
  SurfaceSettings settings;
  settings.intensity_weighting = false;
  extractor.extract(points, settings, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].mean.y(), 10.1, 1e-12);
  EXPECT_NEAR(out[0].covariance(1, 1), 0.01, 1e-12);  // +-0.1 m
  settings.intensity_weighting = true;
  extractor.extract(points, settings, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].mean.y(), 10.15, 1e-12);              // (30*10 + 90*10.2) / 120
  EXPECT_NEAR(out[0].covariance(1, 1), 0.0075, 1e-12);     // 0.25*0.75*0.2^2
  EXPECT_EQ(out[0].count, 20);
}

TEST(SurfacePoints, TransformedMovesEverythingConsistently) {
  const auto points = wall_y10(0.03, 4);
  SurfaceExtractor extractor;
  std::vector<SurfacePoint> out;
  extractor.extract(points, SurfaceSettings{}, out);
  ASSERT_FALSE(out.empty());
  const io::Pose2 pose{3.0, -2.0, 1.2};
  const SurfacePoint moved = transformed(out[0], pose);
  double mx = 0.0, my = 0.0;
  pose.apply(out[0].mean.x(), out[0].mean.y(), mx, my);
  EXPECT_NEAR(moved.mean.x(), mx, 1e-12);
  EXPECT_NEAR(moved.mean.y(), my, 1e-12);
  EXPECT_NEAR(moved.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::atan2(moved.normal.y(), moved.normal.x()),
              io::wrap_angle(std::atan2(out[0].normal.y(), out[0].normal.x()) + 1.2), 1e-12);
  EXPECT_NEAR(moved.covariance.trace(), out[0].covariance.trace(), 1e-12);
  EXPECT_EQ(moved.count, out[0].count);
  EXPECT_EQ(moved.planarity, out[0].planarity);
}

}  // namespace
}  // namespace bfar::odometry
