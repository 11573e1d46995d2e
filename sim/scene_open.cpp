// Open country: a two-lane road (the ego in the left lane, the centreline
// 1.75 m to its right) through fields. Few strong reflectors: hedgerows
// along the road and along field boundaries, isolated trees, wooden
// telegraph poles, fence posts, a sign now and then, distant farm sheds; the
// ground (crops, grass, furrows) returns a textured clutter. No traffic and
// nothing metallic close to the road, so the receiver never saturates.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bfar/sim/scene.hpp"
#include "bfar/sim/world_parts.hpp"

namespace bfar::sim::detail {
namespace {


Route open_route(Xoshiro256pp& rng, double length) {
  Route route(io::Pose2{0.0, 0.0, rng.uniform(-kPi, kPi)});
  route.add_line(rng.uniform(80.0, 250.0));
  while (route.length() < length) {
    const double radius = rng.uniform(120.0, 450.0);
    const double magnitude = rng.uniform(10.0, 50.0) * kPi / 180.0;
    const double angle = rng.bernoulli(0.5) ? magnitude : -magnitude;
    route.add_smooth_turn(angle, radius, kTransitionPerRadius * radius);
    route.add_line(rng.uniform(100.0, 350.0));
  }
  return route;
}

}  // namespace

Trajectory build_open(const SceneRequest& request, World& world) {
  const std::uint64_t seed = request.seed;
  Xoshiro256pp route_rng(stream_seed(seed, Stream::route));
  Route route = open_route(route_rng, request.route_length_m);
  const double s_lo = -220.0, s_hi = route.length() + 220.0;
  Xoshiro256pp rng(stream_seed(seed, Stream::world));

  // Hedgerows along the road, in stretches.
  for (const double lateral : {4.8, -8.5})
    for (double s = s_lo; s < s_hi;) {
      const double len = rng.uniform(60.0, 200.0);
      if (rng.bernoulli(0.5))
        for (double t = s; t < s + len; t += 10.0) {
          const io::Pose2 a = route.offset_pose_at(t, lateral),
                          b = route.offset_pose_at(t + 10.0, lateral);
          parts::add_hedge(world, rng, a.x, a.y, b.x, b.y, rng.uniform(1.0, 2.0));
        }
      s += len + rng.uniform(10.0, 60.0);
    }

  // Field boundaries: hedges or tree lines running away from the road.
  for (double s = s_lo + rng.uniform(0.0, 100.0); s < s_hi; s += rng.uniform(80.0, 250.0)) {
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double start = side > 0 ? 6.0 : 10.0, len = rng.uniform(40.0, 200.0);
    const io::Pose2 a = route.offset_pose_at(s, side * start);
    const io::Pose2 b = route.offset_pose_at(s + rng.uniform(-20.0, 20.0), side * (start + len));
    if (rng.bernoulli(0.6)) {
      parts::add_hedge(world, rng, a.x, a.y, b.x, b.y, rng.uniform(1.0, 2.5));
    } else {
      const int n = static_cast<int>(len / 9.0);
      for (int i = 0; i <= n; ++i) {
        const double f = n > 0 ? static_cast<double>(i) / n : 0.0;
        const double radius = rng.uniform(2.0, 3.5), dy = rng.uniform(-1.0, 1.0),
                     dx = rng.uniform(-1.0, 1.0);
        parts::add_tree(world, rng, a.x + f * (b.x - a.x) + dx, a.y + f * (b.y - a.y) + dy, radius);
      }
    }
  }

  // Isolated trees.
  for (double s = s_lo; s < s_hi; s += rng.uniform(15.0, 50.0)) {
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const double lateral = side * rng.uniform(7.0, 120.0);
    const io::Pose2 p = route.offset_pose_at(s, lateral);
    parts::add_tree(world, rng, p.x, p.y, rng.uniform(2.0, 4.0));
  }

  // Telegraph poles (wood) and fence posts.
  for (double s = s_lo + rng.uniform(0.0, 50.0); s < s_hi; s += rng.uniform(45.0, 60.0)) {
    const io::Pose2 p = route.offset_pose_at(s, -7.5);
    parts::add_pole(world, rng, p.x, p.y, rng.uniform(-1.0, 3.0), false);
  }
  for (double s = s_lo; s < s_hi;) {
    const double len = rng.uniform(50.0, 150.0);
    if (rng.bernoulli(0.3)) parts::add_route_posts(world, rng, route, s, s + len, 6.2, 2.5, -8.0);
    s += len + rng.uniform(20.0, 150.0);
  }
  for (double s = s_lo + rng.uniform(100.0, 400.0); s < s_hi; s += rng.uniform(300.0, 600.0)) {
    const io::Pose2 p = route.offset_pose_at(s, 3.6);
    parts::add_sign(world, rng, p.x, p.y, p.yaw + kPi, rng.uniform(0.6, 1.0));
  }

  // Farm sheds, far from the road.
  for (double s = s_lo + rng.uniform(100.0, 500.0); s < s_hi; s += rng.uniform(500.0, 900.0)) {
    const double side = rng.bernoulli(0.5) ? 1.0 : -1.0;
    const io::Pose2 base = route.offset_pose_at(s, side * rng.uniform(45.0, 140.0));
    for (int n = rng.integer(1, 3); n > 0; --n) {
      const double yaw = base.yaw + rng.uniform(-0.3, 0.3);
      const double depth = rng.uniform(8.0, 15.0), length = rng.uniform(10.0, 30.0),
                   dy = rng.uniform(-25.0, 25.0), dx = rng.uniform(-25.0, 25.0);
      parts::add_box(world, rng, base.x + dx, base.y + dy, yaw, length, depth,
                     parts::corrugated_metal(), SegmentKind::wall, true);
    }
  }

  // Fields: crops, grass and furrows.
  world.ground = GroundModel{19.5f, 6.5f, 3.0f, 2.6f, 9.0f};
  return Trajectory(std::move(route), request.speed_mps, {}, MotionLimits{1.2, 2.0, 2.0});
}

}  // namespace bfar::sim::detail
