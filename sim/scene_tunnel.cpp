// Tunnel: two lanes between smooth concrete walls (left wall 3 m left of the
// ego lane, right wall 6 m to its right). Along-track features are few:
// wall joints every 12.5 m, emergency niches every 120-250 m, metal doors,
// SOS cabinets. The specular walls make strong multipath: first- and
// second-order mirror images of each wall in the other (drawn as ghost
// segments 6 and 12 dB down) and mirror ghosts of the traffic. Traffic: a
// car ahead in the ego lane, overtaking and overtaken cars on the right.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "bfar/sim/scene.hpp"
#include "bfar/sim/world_parts.hpp"

namespace bfar::sim::detail {
namespace {

/// Arc length of the start stop (stops must lie inside the route: one 5 cm grid step).
constexpr double kStartStop = 0.05;
constexpr double kLeft = 3.0, kRight = -6.0;
constexpr double kNicheHalf = 1.75, kNicheDepth = 1.2;

Route tunnel_route(Xoshiro256pp& rng, double length) {
  Route route(io::Pose2{0.0, 0.0, rng.uniform(-kPi, kPi)});
  route.add_line(rng.uniform(150.0, 400.0));
  while (route.length() < length) {
    const double radius = rng.uniform(800.0, 2500.0);
    const double magnitude = rng.uniform(2.0, 8.0) * kPi / 180.0;
    const double angle = rng.bernoulli(0.5) ? magnitude : -magnitude;
    route.add_smooth_turn(angle, radius, kTransitionPerRadius * radius);
    route.add_line(rng.uniform(150.0, 500.0));
  }
  return route;
}

}  // namespace

Trajectory build_tunnel(const SceneRequest& request, World& world) {
  const std::uint64_t seed = request.seed;
  Xoshiro256pp route_rng(stream_seed(seed, Stream::route));
  Route route = tunnel_route(route_rng, request.route_length_m);
  const double s_lo = -220.0, s_hi = route.length() + 220.0;
  Xoshiro256pp rng(stream_seed(seed, Stream::world));
  const SurfaceModel wall = parts::tunnel_wall();

  // Niches, alternating sides.
  std::vector<double> niches[2];
  int side = rng.integer(0, 1);
  for (double s = s_lo + rng.uniform(30.0, 150.0); s < s_hi; s += rng.uniform(120.0, 250.0)) {
    niches[side].push_back(s);
    side = 1 - side;
  }
  for (int w = 0; w < 2; ++w) {
    const double lateral = w == 0 ? kLeft : kRight, out = w == 0 ? 1.0 : -1.0;
    double s = s_lo;
    for (const double n : niches[w]) {
      parts::add_route_wall(world, rng, route, s, n - kNicheHalf, lateral, 6.0, wall,
                            SegmentKind::wall, true);
      // The recess: back wall and two sides, an SOS cabinet inside.
      parts::add_route_wall(world, rng, route, n - kNicheHalf, n + kNicheHalf,
                            lateral + out * kNicheDepth, 6.0, wall, SegmentKind::wall, true);
      for (const double e : {n - kNicheHalf, n + kNicheHalf}) {
        const io::Pose2 a = route.offset_pose_at(e, lateral);
        const io::Pose2 b = route.offset_pose_at(e, lateral + out * kNicheDepth);
        parts::add_wall(world, rng, a.x, a.y, b.x, b.y, wall, SegmentKind::wall, false);
      }
      const io::Pose2 c = route.offset_pose_at(n, lateral + out * (kNicheDepth - 0.25));
      parts::add_box(world, rng, c.x, c.y, c.yaw, 0.8, 0.4, parts::metal_plate(), SegmentKind::rail,
                     false);
      s = n + kNicheHalf;
    }
    parts::add_route_wall(world, rng, route, s, s_hi, lateral, 6.0, wall, SegmentKind::wall, true);
  }

  // Metal doors flush with the walls.
  for (double s = s_lo + rng.uniform(50.0, 250.0); s < s_hi; s += rng.uniform(200.0, 300.0)) {
    const double lateral = rng.bernoulli(0.5) ? kLeft - 0.05 : kRight + 0.05;
    parts::add_route_wall(world, rng, route, s, s + 1.2, lateral, 1.2, parts::metal_plate(),
                          SegmentKind::rail, false);
  }

  // Fittings that give a tunnel its along-track structure: lamp housings and
  // cable-tray brackets on both walls every 8-16 m, retro-reflective
  // delineators every 25 m, hydrant / extinguisher cabinets every 50-80 m.
  for (const double lateral : {kLeft - 0.15, kRight + 0.15}) {
    for (double s = s_lo + rng.uniform(0.0, 10.0); s < s_hi; s += rng.uniform(8.0, 16.0)) {
      const io::Pose2 p = route.offset_pose_at(s, lateral);
      parts::add_pole(world, rng, p.x, p.y, rng.uniform(4.0, 10.0), false);
    }
    for (double s = s_lo + rng.uniform(0.0, 25.0); s < s_hi; s += 25.0) {
      const io::Pose2 p = route.offset_pose_at(s, lateral);
      parts::add_pole(world, rng, p.x, p.y, rng.uniform(10.0, 14.0), false);
    }
    for (double s = s_lo + rng.uniform(0.0, 60.0); s < s_hi; s += rng.uniform(50.0, 80.0)) {
      const double out = lateral > 0.0 ? -0.1 : 0.1;
      parts::add_route_wall(world, rng, route, s, s + 0.8, lateral + out, 0.8,
                            parts::metal_plate(), SegmentKind::rail, false);
    }
  }

  // Mirror images of the walls in each other (first and second order).
  const double width = kLeft - kRight;
  const std::pair<double, float> ghosts[] = {{kLeft + width, -6.0f},
                                             {kRight - width, -6.0f},
                                             {kLeft + 2.0 * width, -12.0f},
                                             {kRight - 2.0 * width, -12.0f}};
  for (const auto& [lateral, loss] : ghosts)
    parts::add_route_wall(world, rng, route, s_lo, s_hi, lateral, 6.0, wall, SegmentKind::ghost,
                          false, loss);

  // Tunnel road surface.
  world.ground = GroundModel{15.0f, 3.5f, 2.0f, 1.5f, 8.0f};

  world.lanes.push_back(route);
  Xoshiro256pp traffic(stream_seed(seed, Stream::traffic));
  const double v0 = request.speed_mps, t = request.duration_s;
  MovingVehicle ahead;
  ahead.lane = 0;
  ahead.s0 = traffic.uniform(40.0, 90.0);
  ahead.speed = v0 + traffic.uniform(1.5, 3.5);  // pulling away, not locked to the ego
  ahead.body = parts::car_body();
  world.vehicles.push_back(ahead);
  // One flow speed for the right lane (cars keep their gaps).
  const double flow = v0 + traffic.uniform(-3.0, 3.0);
  for (double s = -(4.0 * t + 200.0); s < route.length() + 200.0;
       s += traffic.uniform(50.0, 150.0)) {
    MovingVehicle v;
    v.lane = 0;
    v.lateral = -3.5;
    v.s0 = s;
    v.speed = flow + traffic.uniform(-0.3, 0.3);
    v.body = parts::car_body();
    if (traffic.bernoulli(0.2)) {
      v.length = traffic.uniform(10.0, 16.0);
      v.width = 2.5;
    }
    world.vehicles.push_back(v);
  }
  // The recording starts with the car at rest (the logger runs before it
  // pulls away), as real sequences do. Starting at cruise speed, 3.5-5.5 m per
  // scan, put the first scan pair beyond the reach of a registration seeded
  // with zero velocity (CFEAR's association radius is 3 m): it converged to
  // zero motion and its constant-velocity prediction then stayed there.
  return Trajectory(std::move(route), v0, {Stop{kStartStop, 1.0}}, MotionLimits{1.5, 2.0, 2.0});
}

}  // namespace bfar::sim::detail
