// Association (odometry/association.hpp) against brute force: for every
// source point and keyframe, the nearest target within the gate whose normal
// passes the normal gate, ties to the lower index, over all targets. Clouds
// with duplicated means (ties), points on cell edges and far outliers, gates
// reaching one to three cells around.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "bfar/odometry/association.hpp"

namespace bfar::odometry {
namespace {

constexpr double kCellM = 3.0;

SurfacePoint point_at(double x, double y, double normal_angle, double planarity, int count) {
  SurfacePoint p;
  p.mean = {x, y};
  p.normal = {std::cos(normal_angle), std::sin(normal_angle)};
  p.planarity = planarity;
  p.count = count;
  return p;
}

// A cloud in the scan frame: uniform points, some sharing a mean (ties),
// some on cell edges, a few far away.
std::vector<SurfacePoint> cloud(std::mt19937& rng, std::size_t n, double half_width) {
  std::uniform_real_distribution<double> coordinate(-half_width, half_width);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> count(3, 40);
  std::vector<SurfacePoint> out;
  for (std::size_t i = 0; i < n; ++i) {
    double x = coordinate(rng), y = coordinate(rng);
    if (i % 17 == 5) x = kCellM * std::round(x / kCellM);  // on a cell edge
    if (i % 23 == 7 && !out.empty()) {                      // a tie with an earlier point
      x = out[i / 2].mean.x();
      y = out[i / 2].mean.y();
    }
    out.push_back(point_at(x, y, angle(rng), unit(rng), count(rng)));
  }
  out.push_back(point_at(4.0e5, -2.5e5, 0.3, 0.5, 10));
  out.push_back(point_at(-7.0e4, 9.0e4, 1.3, 0.5, 10));
  out.push_back(point_at(3.0e3, 1.0, 2.3, 0.5, 10));
  return out;
}

// The nearest of `targets` to m within the gate whose normal passes, ties to
// the lower index, by looking at every target.
NearestGrid::Nearest brute_nearest(std::span<const SurfacePoint> targets, const Eigen::Vector2d& m,
                                   const Eigen::Vector2d& n, double gate2, double cos_gate) {
  NearestGrid::Nearest best{-1, gate2};
  for (std::size_t j = 0; j < targets.size(); ++j) {
    const double d2 = (targets[j].mean - m).squaredNorm();
    if (d2 > best.d2 || (best.index >= 0 && d2 == best.d2)) continue;
    if (n.dot(targets[j].normal) < cos_gate) continue;
    best = {static_cast<std::int64_t>(j), d2};
  }
  return best;
}

// What associate() must return, by looking at every target.
std::vector<Correspondence> brute_force(std::span<const SurfacePoint> source,
                                        const KeyframeWindow& window, const io::Pose2& pose,
                                        double gate, const RegistrationSettings& settings) {
  std::vector<Correspondence> out;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double cos_gate = std::cos(settings.normal_angle_gate_deg * std::numbers::pi / 180.0);
  for (std::size_t k = 0; k < window.size(); ++k) {
    const auto& targets = window[k].points;
    for (std::size_t i = 0; i < source.size(); ++i) {
      const SurfacePoint& src = source[i];
      // Moved as associate() moves it, so the distances are the same bits.
      const auto [m, n] = moved(src, pose, c, s);
      const std::int64_t best = brute_nearest(targets, m, n, gate * gate, cos_gate).index;
      if (best < 0) continue;
      SurfacePoint src_world = src;
      src_world.normal = n;
      out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k),
                     static_cast<std::uint32_t>(best),
                     residual_weight(settings.weighting, src_world,
                                     targets[static_cast<std::size_t>(best)])});
    }
  }
  return out;
}

TEST(Association, IsTheBruteForceArgminForEveryGateAndPose) {
  std::mt19937 rng(11);
  KeyframeWindow window(3, kCellM);
  window.add(0, 0, io::Pose2{}, cloud(rng, 900, 60.0));
  window.add(1, 1, io::Pose2{1.5, -0.4, 0.02}, cloud(rng, 700, 60.0));
  window.add(2, 2, io::Pose2{3.1, -0.9, 0.05}, cloud(rng, 800, 60.0));
  const std::vector<SurfacePoint> source = cloud(rng, 600, 60.0);
  RegistrationSettings settings;
  std::vector<Correspondence> got;
  std::size_t compared = 0;
  for (const double gate : {kCellM, 2.0 * kCellM, 2.0, 7.5}) {
    for (const io::Pose2& pose :
         {io::Pose2{}, io::Pose2{2.7, -1.1, 0.04}, io::Pose2{-40.0, 25.0, -2.5}}) {
      for (const double normal_gate_deg : {30.0, 180.0}) {
        settings.normal_angle_gate_deg = normal_gate_deg;
        associate(source, window, pose, gate, settings, got);
        const std::vector<Correspondence> want = brute_force(source, window, pose, gate, settings);
        ASSERT_EQ(got.size(), want.size()) << "gate " << gate << ", pose x " << pose.x;
        for (std::size_t q = 0; q < want.size(); ++q) {
          ASSERT_EQ(got[q].source, want[q].source) << q;
          ASSERT_EQ(got[q].keyframe, want[q].keyframe) << q;
          ASSERT_EQ(got[q].target, want[q].target) << "source " << want[q].source << ", gate " << gate;
          ASSERT_EQ(got[q].weight, want[q].weight) << q;
        }
        compared += want.size();
      }
    }
  }
  EXPECT_GT(compared, 10000u);  // the clouds did overlap
}

// A cloud far wider than the grid's box: a third of its points are outliers
// up to 10^5 m away (so that the row pruning, off beyond 10^6 m, is on for
// the far queries too), which the grid clamps into its border cells. Every
// query, inside the cloud or among the outliers, still gets the exact
// nearest point.
TEST(NearestGrid, StaysExactWhenOutliersAreClampedIntoTheBorder) {
  std::mt19937 rng(29);
  std::vector<SurfacePoint> points = cloud(rng, 400, 50.0);
  std::uniform_real_distribution<double> far(-1.0e5, 1.0e5);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 200; ++i) points.push_back(point_at(far(rng), far(rng), angle(rng), 0.5, 5));
  for (int i = 0; i < 20; ++i) {  // a few neighbours for the far queries below
    const SurfacePoint& p = points[400 + static_cast<std::size_t>(i)];
    points.push_back(point_at(p.mean.x() + 0.5, p.mean.y() - 0.25, angle(rng), 0.5, 5));
  }
  NearestGrid grid;
  grid.build(points, kCellM);
  ASSERT_EQ(grid.size(), points.size());
  std::uniform_real_distribution<double> near(-60.0, 60.0);
  std::size_t found = 0;
  for (int q = 0; q < 2000; ++q) {
    Eigen::Vector2d m(near(rng), near(rng));
    if (q % 4 == 3) m = points[400 + static_cast<std::size_t>(q % 20)].mean + Eigen::Vector2d(0.3, 0.2);
    const double a = angle(rng);
    const Eigen::Vector2d n(std::cos(a), std::sin(a));
    for (const double gate : {kCellM, 2.0 * kCellM}) {
      const auto reach = static_cast<std::int32_t>(std::ceil(gate / kCellM - 1e-9));
      const double cos_gate = std::cos(60.0 * std::numbers::pi / 180.0);
      const NearestGrid::Nearest want = brute_nearest(points, m, n, gate * gate, cos_gate);
      const NearestGrid::Nearest got = grid.find(m, n, gate * gate, cos_gate, reach);
      ASSERT_EQ(got.index, want.index) << "query " << q << " at " << m.transpose() << ", gate " << gate;
      if (want.index >= 0) {
        EXPECT_EQ(got.d2, want.d2);
        ++found;
      }
    }
  }
  EXPECT_GT(found, 1000u);
}

TEST(Association, FindsNothingInAnEmptyWindowOrKeyframe) {
  std::mt19937 rng(3);
  const std::vector<SurfacePoint> source = cloud(rng, 50, 20.0);
  std::vector<Correspondence> got(5);
  KeyframeWindow window(2, kCellM);
  associate(source, window, io::Pose2{}, kCellM, RegistrationSettings{}, got);
  EXPECT_TRUE(got.empty());
  window.add(0, 0, io::Pose2{}, {});
  associate(source, window, io::Pose2{}, kCellM, RegistrationSettings{}, got);
  EXPECT_TRUE(got.empty());
}

}  // namespace
}  // namespace bfar::odometry
