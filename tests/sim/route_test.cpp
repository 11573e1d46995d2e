// Clothoids and smooth turns of sim::Route: the geometry against a brute-force
// integration, continuous curvature, and a vehicle whose yaw rate ramps
// instead of stepping (sim/route.hpp says why).
#include "bfar/sim/route.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bfar/core/error.hpp"
#include "bfar/sim/trajectory.hpp"
#include "../test_units.hpp"

namespace bfar::sim {
namespace {

using bfar::test::kPi;

/// Midpoint-rule integration of the heading, 10^6 steps: slow but plainly right.
io::Pose2 integrate(const io::Pose2& start, double length, double k0, double rate) {
  const int steps = 1000000;
  const double h = length / steps;
  double x = start.x, y = start.y;
  for (int i = 0; i < steps; ++i) {
    const double u = (i + 0.5) * h;
    const double heading = start.yaw + k0 * u + 0.5 * rate * u * u;
    x += h * std::cos(heading);
    y += h * std::sin(heading);
  }
  return {x, y, start.yaw + k0 * length + 0.5 * rate * length * length};
}

TEST(Route, ClothoidMatchesABruteForceIntegration) {
  const io::Pose2 start{3.0, -2.0, 0.4};
  for (const double rate : {0.005, -0.02, 0.3}) {
    const double length = 25.0, k0 = 0.01;
    const io::Pose2 got = advance(start, length, k0, rate);
    const io::Pose2 want = integrate(start, length, k0, rate);
    EXPECT_NEAR(got.x, want.x, 1e-7) << "rate " << rate;
    EXPECT_NEAR(got.y, want.y, 1e-7) << "rate " << rate;
    EXPECT_NEAR(std::remainder(got.yaw - want.yaw, 2 * kPi), 0.0, 1e-12) << "rate " << rate;
  }
}

TEST(Route, SmoothTurnKeepsTheAngleAndRampsTheCurvature) {
  const double radius = 7.0, transition = 5.25;
  Route r(io::Pose2{0.0, 0.0, 0.0});
  r.add_line(10.0);
  r.add_smooth_turn(kPi / 2, radius, transition);
  r.add_line(10.0);
  EXPECT_NEAR(r.end_pose().yaw, kPi / 2, 1e-12);
  // Two clothoids of L and an arc of (angle R - L): one L longer than the arc.
  EXPECT_NEAR(r.length(), 20.0 + kPi / 2 * radius + transition, 1e-12);
  // Curvature: 0 on the line, linear up to 1/R over the transition, 1/R on
  // the arc, back to 0; never a step.
  EXPECT_DOUBLE_EQ(r.curvature_at(9.99), 0.0);
  EXPECT_NEAR(r.curvature_at(10.0 + transition / 2), 0.5 / radius, 1e-12);
  EXPECT_NEAR(r.curvature_at(10.0 + transition + 0.1), 1.0 / radius, 1e-12);
  double largest_jump = 0.0;
  for (double s = 0.0; s < r.length(); s += 0.01)
    largest_jump = std::max(largest_jump, std::abs(r.curvature_at(s + 0.01) - r.curvature_at(s)));
  EXPECT_LT(largest_jump, 0.01 / (radius * transition) + 1e-12);
  // Position and heading are continuous across the pieces.
  for (const RoutePiece& p : r.pieces()) {
    if (p.s0 == 0.0) continue;
    const io::Pose2 before = r.pose_at(p.s0 - 1e-7), after = r.pose_at(p.s0 + 1e-7);
    EXPECT_NEAR(before.x, after.x, 1e-6);
    EXPECT_NEAR(before.y, after.y, 1e-6);
    EXPECT_NEAR(before.yaw, after.yaw, 1e-6);
  }
  // A right-angle turn is symmetric, so it reaches as far forward as sideways
  // (what scene_urban relies on), and farther than the plain arc's radius.
  const io::Pose2 end = smooth_turn_end(kPi / 2, radius, transition);
  EXPECT_NEAR(end.x, end.y, 1e-9);
  EXPECT_GT(end.x, radius);
  // Zero transition is the plain arc; a turn too short for two transitions
  // is two clothoids meeting at 1/R.
  const io::Pose2 arc = smooth_turn_end(kPi / 2, radius, 0.0);
  EXPECT_NEAR(arc.x, radius, 1e-12);
  EXPECT_NEAR(arc.y, radius, 1e-12);
  Route small(io::Pose2{0.0, 0.0, 0.0});
  small.add_smooth_turn(-0.1, 1000.0, 750.0);
  EXPECT_EQ(small.pieces().size(), 2u);
  EXPECT_NEAR(small.end_pose().yaw, -0.1, 1e-12);
  EXPECT_NEAR(small.curvature_at(100.0), -1e-3, 1e-12);
  EXPECT_THROW(small.add_smooth_turn(0.1, 10.0, -1.0), ConfigError);
  EXPECT_THROW(small.add_smooth_turn(0.1, 0.0, 1.0), ConfigError);
  EXPECT_THROW(small.add_clothoid(std::nan(""), 0.0), ConfigError);
}

/// Largest change of the per-sweep yaw increment between consecutive 0.25 s
/// sweeps, over the largest increment: near 1 when the yaw rate steps.
double yaw_rate_step(const Route& route) {
  const Trajectory t(route, 8.0);
  double largest_step = 0.0, largest_rate = 0.0, previous = 0.0;
  for (double time = 0.25; time < t.duration(); time += 0.25) {
    const double turned =
        std::remainder(t.pose_at(time).yaw - t.pose_at(time - 0.25).yaw, 2 * kPi);
    largest_step = std::max(largest_step, std::abs(turned - previous));
    largest_rate = std::max(largest_rate, std::abs(turned));
    previous = turned;
  }
  return largest_step / largest_rate;
}

TEST(Trajectory, SmoothTurnRampsTheYawRateAnArcSteps) {
  Route arc(io::Pose2{0.0, 0.0, 0.0}), smooth(io::Pose2{0.0, 0.0, 0.0});
  arc.add_line(40.0);
  arc.add_turn(kPi / 2, 7.0);
  arc.add_line(40.0);
  smooth.add_line(40.0);
  smooth.add_smooth_turn(kPi / 2, 7.0, kTransitionPerRadius * 7.0);
  smooth.add_line(40.0);
  EXPECT_GT(yaw_rate_step(arc), 0.6);
  EXPECT_LT(yaw_rate_step(smooth), 0.4);
}

}  // namespace
}  // namespace bfar::sim
