// SpatialHash against brute force, and its deterministic order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bfar/odometry/spatial_hash.hpp"

namespace bfar::odometry {
namespace {

TEST(SpatialHash, GroupsEveryPointIntoItsCellInInputOrder) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-80.0, 80.0);
  std::vector<double> xs(3000), ys(3000);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    xs[i] = u(rng);
    ys[i] = u(rng);
  }
  SpatialHash hash;
  for (const double side : {0.5, 3.0, 20.0}) {
    hash.build(xs.size(), side, [&](std::size_t i, double& x, double& y) {
      x = xs[i];
      y = ys[i];
    });
    EXPECT_EQ(hash.size(), xs.size());
    std::vector<int> seen(xs.size(), 0);
    for (std::size_t k = 0; k < hash.cells(); ++k) {
      const CellCoord c = hash.cell_coord(k);
      const auto members = hash.cell_points(k);
      ASSERT_FALSE(members.empty());
      EXPECT_TRUE(std::is_sorted(members.begin(), members.end()));
      const auto looked_up = hash.points_in(c.ix, c.iy);
      EXPECT_EQ(looked_up.data(), members.data());
      for (const auto i : members) {
        ++seen[i];
        EXPECT_EQ(c.ix, static_cast<std::int32_t>(std::floor(xs[i] / side)));
        EXPECT_EQ(c.iy, static_cast<std::int32_t>(std::floor(ys[i] / side)));
      }
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
    EXPECT_TRUE(hash.points_in(100000, 100000).empty());
    // Cells are numbered by first appearance: point 0 is in cell 0.
    EXPECT_EQ(hash.cell_points(0)[0], 0u);
  }
  hash.build(0, 1.0, [](std::size_t, double&, double&) {});
  EXPECT_EQ(hash.cells(), 0u);
  EXPECT_TRUE(hash.points_in(0, 0).empty());
}

// The ways a cloud reaches the table: runs of points in one cell (a scan's
// rays, which the last-cell shortcut skips), negative coordinates and one on
// a cell edge, and more cells than the table has
// slots (it grows mid-build, then is reused smaller), each against the
// brute-force cell of every point, with cell_number(), indices() and
// cell_begin() agreeing with cell_points().
TEST(SpatialHash, RunsNegativeCoordinatesAndGrowthKeepEveryCellExact) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  std::uniform_int_distribution<int> run(1, 12);
  SpatialHash hash;
  for (const std::size_t n : {200u, 20000u, 50u, 20000u}) {
    std::vector<double> xs, ys;
    while (xs.size() < n) {
      const double x = u(rng), y = u(rng);
      for (int k = run(rng); k > 0 && xs.size() < n; --k) {
        xs.push_back(x + 0.01 * k);
        ys.push_back(y - 0.01 * k);
      }
    }
    xs[0] = -3.0;  // exactly on a cell edge, negative
    ys[0] = -0.0;
    const double side = 1.5;
    hash.build(n, side, [&](std::size_t i, double& x, double& y) {
      x = xs[i];
      y = ys[i];
    });
    ASSERT_EQ(hash.size(), n);
    std::vector<int> seen(n, 0);
    std::uint32_t previous_first = 0;
    for (std::size_t k = 0; k < hash.cells(); ++k) {
      const CellCoord c = hash.cell_coord(k);
      const auto members = hash.cell_points(k);
      ASSERT_FALSE(members.empty());
      if (k > 0) {
        EXPECT_GT(members[0], previous_first) << "cells in first-appearance order";
      }
      previous_first = members[0];
      EXPECT_EQ(hash.cell_number(c.ix, c.iy), static_cast<std::int32_t>(k));
      EXPECT_EQ(hash.indices().data() + hash.cell_begin(k), members.data());
      EXPECT_EQ(hash.cell_begin(k + 1) - hash.cell_begin(k), members.size());
      for (const auto i : members) {
        ++seen[i];
        ASSERT_EQ(c.ix, static_cast<std::int32_t>(std::floor(xs[i] / side))) << xs[i];
        ASSERT_EQ(c.iy, static_cast<std::int32_t>(std::floor(ys[i] / side))) << ys[i];
      }
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int v) { return v == 1; }));
    EXPECT_EQ(hash.cell_coord(0).ix, -2);
    EXPECT_EQ(hash.cell_coord(0).iy, 0);
    EXPECT_EQ(hash.cell_number(100000, -100000), -1);
  }
}

}  // namespace
}  // namespace bfar::odometry
