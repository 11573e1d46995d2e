// Highway: a dual carriageway of long straights and gentle curves. The ego
// drives in the middle of three lanes. Cross-section (metres, left of the
// ego lane positive): own lanes +3.5, 0, -3.5; left guard rail +7.5 with
// posts every 2 m; concrete median barrier -6.5 with light poles; opposite
// lanes -9.5, -13, -16.5; outer guard rail -20.5. Beyond the rails: verges
// with trees and shrubs, now and then noise barriers, signs, overpasses
// (piers and abutments). Traffic in every lane; slower cars on the left
// (overtaken), faster on the right, oncoming traffic across the median. The
// drive starts at rest and pulls away (1.5 m/s^2) to the cruise speed.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bfar/sim/scene.hpp"
#include "bfar/sim/world_parts.hpp"

namespace bfar::sim::detail {
namespace {

/// Arc length of the start stop (stops must lie inside the route: one 5 cm grid step).
constexpr double kStartStop = 0.05;

Route highway_route(Xoshiro256pp& rng, double length) {
  Route route(io::Pose2{0.0, 0.0, rng.uniform(-kPi, kPi)});
  route.add_line(rng.uniform(150.0, 400.0));
  while (route.length() < length) {
    const double radius = rng.uniform(700.0, 2500.0);
    const double magnitude = rng.uniform(3.0, 15.0) * kPi / 180.0;
    const double angle = rng.bernoulli(0.5) ? magnitude : -magnitude;
    route.add_smooth_turn(angle, radius, kTransitionPerRadius * radius);
    route.add_line(rng.uniform(200.0, 700.0));
  }
  return route;
}

MovingVehicle vehicle(Xoshiro256pp& rng, double lateral, double s0, double speed) {
  MovingVehicle v;
  v.lane = 0;
  v.lateral = lateral;
  v.s0 = s0;
  v.speed = speed;
  v.body = parts::car_body();
  if (rng.bernoulli(0.25)) {  // lorry
    v.length = rng.uniform(10.0, 16.5);
    v.width = 2.5;
    v.body.diffuse_db += 2.0f;
    v.corner_rcs_db = 12.0f;
  } else {
    v.length = rng.uniform(3.9, 5.0);
    v.width = rng.uniform(1.7, 1.95);
  }
  return v;
}

}  // namespace

Trajectory build_highway(const SceneRequest& request, World& world) {
  const std::uint64_t seed = request.seed;
  Xoshiro256pp route_rng(stream_seed(seed, Stream::route));
  Route route = highway_route(route_rng, request.route_length_m);
  const double s_lo = -220.0, s_hi = route.length() + 220.0;
  Xoshiro256pp rng(stream_seed(seed, Stream::world));

  // Barriers, rails and their posts.
  parts::add_route_wall(world, rng, route, s_lo, s_hi, 7.5, 4.0, parts::guard_rail(),
                        SegmentKind::rail, false);
  // Steel posts (C-profile with blockouts) every 2 m behind the rails.
  parts::add_route_posts(world, rng, route, s_lo, s_hi, 7.6, 2.0, 0.0);
  // The median barrier is low (the sensor sees over it) but specular: it mirrors traffic.
  parts::add_route_wall(world, rng, route, s_lo, s_hi, -6.5, 6.0, parts::median_barrier(),
                        SegmentKind::rail, true);
  parts::add_route_wall(world, rng, route, s_lo, s_hi, -20.5, 4.0, parts::guard_rail(),
                        SegmentKind::rail, false);
  parts::add_route_posts(world, rng, route, s_lo, s_hi, -20.6, 2.0, 0.0);
  // Retro-reflective delineators on the rails and the barrier (corner
  // reflectors, bright and compact) every 50 m, not in phase with each other.
  for (const double lateral : {7.55, -6.4, -20.55})
    for (double s = s_lo + rng.uniform(0.0, 50.0); s < s_hi; s += 50.0) {
      const io::Pose2 p = route.offset_pose_at(s, lateral);
      parts::add_pole(world, rng, p.x, p.y, rng.uniform(12.0, 16.0), false);
    }

  // Light poles on the median, marker posts on the verge.
  for (double s = s_lo + rng.uniform(0.0, 50.0); s < s_hi; s += rng.uniform(45.0, 60.0)) {
    const io::Pose2 p = route.offset_pose_at(s, -6.5);
    parts::add_pole(world, rng, p.x, p.y, rng.uniform(9.0, 12.0), true);
  }
  for (double s = s_lo; s < s_hi; s += 100.0) {
    const io::Pose2 p = route.offset_pose_at(s, 8.3);
    parts::add_pole(world, rng, p.x, p.y, 2.0, false);
  }
  // Lamp posts and emergency-phone / camera masts on the verge.
  for (double s = s_lo + rng.uniform(0.0, 60.0); s < s_hi; s += rng.uniform(60.0, 140.0)) {
    const io::Pose2 p = route.offset_pose_at(s, rng.uniform(8.5, 10.0));
    parts::add_pole(world, rng, p.x, p.y, rng.uniform(8.0, 13.0), true);
  }

  // Verges: trees, shrubs, fences; now and then a noise barrier.
  for (double s = s_lo; s < s_hi; s += rng.uniform(8.0, 22.0)) {
    const bool left = rng.bernoulli(0.5);
    const double lateral = left ? rng.uniform(11.0, 45.0) : -rng.uniform(24.0, 60.0);
    const io::Pose2 p = route.offset_pose_at(s, lateral);
    if (rng.bernoulli(0.6))
      parts::add_tree(world, rng, p.x, p.y, rng.uniform(1.5, 3.5));
    else {
      const double dl = rng.uniform(-1.0, 1.0), ds = rng.uniform(4.0, 12.0);
      const io::Pose2 q = route.offset_pose_at(s + ds, lateral + dl);
      parts::add_hedge(world, rng, p.x, p.y, q.x, q.y, rng.uniform(1.0, 2.5));
    }
  }
  for (double s = s_lo + rng.uniform(100.0, 400.0); s < s_hi; s += rng.uniform(500.0, 1200.0)) {
    const double len = rng.uniform(150.0, 400.0);
    const bool left = rng.bernoulli(0.5);
    parts::add_route_wall(world, rng, route, s, s + len, left ? 11.5 : -24.5, 4.0,
                          parts::concrete_barrier(), SegmentKind::wall, true);
  }

  // Signs and overpasses.
  for (double s = s_lo + rng.uniform(50.0, 300.0); s < s_hi; s += rng.uniform(120.0, 350.0)) {
    const io::Pose2 p = route.offset_pose_at(s, rng.bernoulli(0.7) ? 10.0 : -6.9);
    parts::add_sign(world, rng, p.x, p.y, p.yaw + kPi, rng.uniform(1.5, 3.5));
  }
  for (double s = s_lo + rng.uniform(200.0, 600.0); s < s_hi; s += rng.uniform(600.0, 1200.0)) {
    for (const double lateral : {10.5, -6.5, -23.5}) {
      const io::Pose2 p = route.offset_pose_at(s, lateral);
      parts::add_box(world, rng, p.x, p.y, p.yaw, 1.4, 1.4, parts::concrete_barrier(),
                     SegmentKind::wall, true);
    }
    parts::add_route_wall(world, rng, route, s - 15.0, s + 15.0, 13.0, 5.0,
                          parts::concrete_barrier(), SegmentKind::wall, true);
    parts::add_route_wall(world, rng, route, s - 15.0, s + 15.0, -26.0, 5.0,
                          parts::concrete_barrier(), SegmentKind::wall, true);
  }

  // Asphalt, verges and embankments.
  world.ground = GroundModel{9.0f, 5.0f, 2.5f, 1.5f, 8.0f};

  // Traffic, on lanes that follow the ego route.
  world.lanes.push_back(route);
  Xoshiro256pp traffic(stream_seed(seed, Stream::traffic));
  const double v0 = request.speed_mps, t = request.duration_s;
  const double back = 8.0 * t + 250.0, ahead = route.length() + 250.0;
  // One flow speed per lane, so cars keep their gaps (+-0.3 m/s each).
  const auto jitter = [&] { return traffic.uniform(-0.3, 0.3); };
  const double slow = std::max(5.0, v0 - traffic.uniform(4.0, 8.0)),
               fast = v0 + traffic.uniform(4.0, 8.0);
  for (double s = -back; s < ahead; s += traffic.uniform(60.0, 160.0))  // slower, on the left
    world.vehicles.push_back(vehicle(traffic, 3.5, s, slow + jitter()));
  for (double s = -back; s < ahead; s += traffic.uniform(70.0, 180.0))  // faster, on the right
    world.vehicles.push_back(vehicle(traffic, -3.5, s, fast + jitter()));
  // Ahead in the ego lane, a little faster (pulling away): traffic never
  // keeps exactly the ego speed for long, and a car locked to the sensor
  // would pull registration towards zero motion.
  const double ahead_flow = v0 + traffic.uniform(1.5, 4.0);
  for (double s = traffic.uniform(40.0, 80.0); s < ahead; s += traffic.uniform(80.0, 200.0))
    world.vehicles.push_back(vehicle(traffic, 0.0, s, ahead_flow + jitter()));
  const double oncoming = ahead + 1.3 * (v0 + 8.0) * t;
  for (const double lateral : {-9.5, -13.0, -16.5}) {
    const double flow = v0 + traffic.uniform(-4.0, 4.0);
    for (double s = traffic.uniform(0.0, 100.0); s < oncoming; s += traffic.uniform(50.0, 140.0))
      world.vehicles.push_back(vehicle(traffic, lateral, s, -(flow + jitter())));
  }
  // The recording starts with the car at rest (the logger runs before it
  // pulls away), as real sequences do. Starting at cruise speed, 3.5-5.5 m per
  // scan, put the first scan pair beyond the reach of a registration seeded
  // with zero velocity (CFEAR's association radius is 3 m): it converged to
  // zero motion and its constant-velocity prediction then stayed there.
  return Trajectory(std::move(route), v0, {Stop{kStartStop, 1.0}}, MotionLimits{1.5, 2.0, 2.0});
}

}  // namespace bfar::sim::detail
