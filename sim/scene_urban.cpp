// Urban: a Manhattan street grid with irregular block sizes. The vehicle
// drives on the left (as in Oxford) along the streets, going straight or
// turning at intersections, and stops at some of them. Blocks are filled
// with buildings (brick, stone or glass façades of varying setback, with
// alleys between some), streets with parked cars, street lights, trees,
// signs, bollards and bus shelters; oncoming traffic drives in the other lane.
//
// Street cross-section (metres from the centreline): lanes +-1.75, parking
// strips 3.5-5.5 (cars at 4.5), kerb 5.5, pavement to the building line at
// the street's half width (8.5-12).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <tuple>
#include <vector>

#include "bfar/sim/scene.hpp"
#include "bfar/sim/world_parts.hpp"

namespace bfar::sim::detail {
namespace {

constexpr double kLane = 1.75;  // ego lane centre, left of the centreline

// Street centre lines along one axis: positions and half widths, indexed
// around 0 (irregular spacing, 65-120 m).
class StreetAxis {
 public:
  StreetAxis(std::uint64_t seed, int count) : count_(count) {
    pos_.assign(static_cast<std::size_t>(2 * count + 1), 0.0);
    half_.resize(pos_.size());
    for (int i = 1; i <= count; ++i) {
      pos_[idx(i)] = pos_[idx(i - 1)] + spacing(seed, i - 1);
      pos_[idx(-i)] = pos_[idx(-i + 1)] - spacing(seed, -i);
    }
    for (int i = -count; i <= count; ++i)
      half_[idx(i)] = 8.5 + 3.5 * hash_uniform(hash_combine(
                                      seed, 0x4a1f0000ULL + static_cast<std::uint64_t>(i + count)));
  }
  double pos(int i) const { return pos_[idx(std::clamp(i, -count_, count_))]; }
  double half(int i) const { return half_[idx(std::clamp(i, -count_, count_))]; }
  int count() const { return count_; }

 private:
  static double spacing(std::uint64_t seed, int i) {
    return 65.0 +
           55.0 * hash_uniform(hash_combine(seed, static_cast<std::uint64_t>(i + (1 << 20))));
  }
  std::size_t idx(int i) const { return static_cast<std::size_t>(i + count_); }
  int count_;
  std::vector<double> pos_, half_;
};

struct Grid {
  StreetAxis x, y;  // x: vertical streets (x = const), y: horizontal streets
};

struct Dir {
  int dx, dy;
  Dir left() const { return {-dy, dx}; }
  Dir right() const { return {dy, -dx}; }
};

// The route: a walk on the grid. Returns the route and the stops.
Route urban_route(const Grid& g, Xoshiro256pp& rng, double length, std::vector<Stop>& stops) {
  int ni = 1, nk = 0;  // next intersection
  Dir d{1, 0};
  double px = g.x.pos(0) + 0.35 * (g.x.pos(1) - g.x.pos(0)), py = g.y.pos(0) + kLane;
  Route route(io::Pose2{px, py, 0.0});
  bool first = true;
  while (route.length() < length) {
    const double cx = g.x.pos(ni), cy = g.y.pos(nk);
    const double u = rng.uniform();
    const int action = first ? 0 : (u < 0.5 ? 0 : (u < 0.75 ? 1 : 2));  // straight, left, right
    first = false;
    // Stop line 3 m before the crossing street's building line.
    const double cross_half = d.dx != 0 ? g.x.half(ni) : g.y.half(nk);
    const double to_centre = (cx - px) * d.dx + (cy - py) * d.dy;
    const double to_stop = to_centre - cross_half - 3.0;
    if (rng.bernoulli(0.3) && to_stop > 8.0)
      stops.push_back({route.length() + to_stop, rng.uniform(2.0, 6.0)});
    if (action == 0) {
      route.add_line(to_centre);
      px += to_centre * d.dx, py += to_centre * d.dy;
    } else {
      const Dir nd = action == 1 ? d.left() : d.right();
      const double radius = action == 1 ? 7.0 : 10.0;  // driving on the left: left turns are tight
      // Corner: where the current lane line meets the new one.
      double qx, qy;
      if (d.dx != 0) {
        qx = cx - kLane * nd.dy;
        qy = cy + kLane * d.dx;
      } else {
        qx = cx - kLane * d.dy;
        qy = cy + kLane * nd.dx;
      }
      // A right-angle clothoid turn is symmetric: it reaches `reach` metres
      // along the old direction and as far along the new one, so starting it
      // `reach` before the corner ends it on the new lane line.
      const double angle = action == 1 ? 0.5 * kPi : -0.5 * kPi;
      const double transition = kTransitionPerRadius * radius;
      const double reach = smooth_turn_end(angle, radius, transition).x;
      const double to_corner = (qx - px) * d.dx + (qy - py) * d.dy;
      route.add_line(std::max(0.0, to_corner - reach));
      route.add_smooth_turn(angle, radius, transition);
      px = qx + reach * nd.dx, py = qy + reach * nd.dy;
      d = nd;
    }
    ni += d.dx, nk += d.dy;
    if (std::abs(ni) >= g.x.count() - 1 || std::abs(nk) >= g.y.count() - 1) break;  // grid edge
  }
  return route;
}

struct Side {
  double x0, y0, x1, y1;  // kerb-parallel line from (x0,y0) to (x1,y1) at the centreline
  double nx, ny;          // unit normal pointing to this side
  double half;            // street half width (building line)
};

void furnish_street_side(World& w, Xoshiro256pp& rng, const Side& s, bool trees, bool parking) {
  const double len = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
  if (len < 10.0) return;
  const double ux = (s.x1 - s.x0) / len, uy = (s.y1 - s.y0) / len;
  const double yaw = std::atan2(uy, ux);
  const auto at = [&](double t, double lateral, double& x, double& y) {
    x = s.x0 + ux * t + s.nx * lateral;
    y = s.y0 + uy * t + s.ny * lateral;
  };
  double x, y;
  if (parking)
    for (double t = 9.0; t + 9.0 < len; t += 6.0) {
      if (!rng.bernoulli(0.55)) continue;
      const double dl = rng.uniform(-0.15, 0.15), dt = rng.uniform(-0.4, 0.4);
      at(t + dt, 4.5 + dl, x, y);
      const double facing = yaw + (rng.bernoulli(0.5) ? kPi : 0.0);
      parts::add_parked_car(w, rng, x, y, facing + rng.normal(0.0, 0.03));
    }
  const double light_step = rng.uniform(26.0, 34.0);
  for (double t = rng.uniform(2.0, light_step); t < len; t += light_step) {
    at(t, 6.0, x, y);
    parts::add_pole(w, rng, x, y, rng.uniform(8.0, 12.0), true);
  }
  if (trees) {
    const double step = rng.uniform(9.0, 14.0);
    for (double t = rng.uniform(2.0, step); t < len; t += step) {
      at(t, std::min(7.0, s.half - 1.0), x, y);
      parts::add_tree(w, rng, x, y, rng.uniform(1.5, 2.8));
    }
  }
  for (int n = rng.integer(1, 3); n > 0; --n) {
    at(rng.uniform(0.0, len), 5.9, x, y);
    const double height = rng.uniform(0.5, 0.9);
    parts::add_sign(w, rng, x, y, yaw + (rng.bernoulli(0.5) ? 0.0 : kPi), height);
  }
  for (int n = rng.integer(0, 4); n > 0; --n) {
    const double lateral = rng.uniform(5.7, s.half - 0.5);
    at(rng.uniform(0.0, len), lateral, x, y);
    parts::add_pole(w, rng, x, y, rng.uniform(-3.0, 4.0), false);
  }
  if (rng.bernoulli(0.08)) {
    at(rng.uniform(5.0, len - 5.0), s.half - 1.2, x, y);
    parts::add_box(w, rng, x, y, yaw, 3.5, 1.4, parts::glass_facade(rng), SegmentKind::rail, false);
  }
}

SurfaceModel facade(Xoshiro256pp& rng, bool& mirror) {
  const double u = rng.uniform();
  if (u < 0.5) {
    mirror = rng.bernoulli(0.3);
    return parts::brick_facade(rng);
  }
  if (u < 0.8) {
    mirror = false;
    return parts::stone_facade(rng);
  }
  mirror = true;
  return parts::glass_facade(rng);
}

// Buildings along one side of a block: the side runs from a to b (block
// corners), the block interior is on the left of a->b.
void fill_block_side(World& w, Xoshiro256pp& rng, double ax, double ay, double bx, double by,
                     double depth) {
  const double len = std::hypot(bx - ax, by - ay);
  const double ux = (bx - ax) / len, uy = (by - ay) / len;
  const double nx = -uy, ny = ux;  // into the block
  for (double t = 0.0; t < len - 4.0;) {
    const double front = std::min(rng.uniform(8.0, 30.0), len - t);
    const double setback = rng.bernoulli(0.3) ? rng.uniform(0.5, 3.0) : 0.0;
    const double u = rng.uniform();
    const double cx = ax + ux * (t + 0.5 * front), cy = ay + uy * (t + 0.5 * front);
    if (u < 0.08) {
      // An open lot: a low wall at the building line, sometimes trees behind it.
      parts::add_wall(w, rng, ax + ux * t, ay + uy * t, ax + ux * (t + front),
                      ay + uy * (t + front), parts::concrete_barrier(), SegmentKind::rail, false);
      if (rng.bernoulli(0.6))
        parts::add_tree(w, rng, cx + nx * 0.5 * depth, cy + ny * 0.5 * depth,
                        rng.uniform(2.0, 3.5));
    } else {
      bool mirror = false;
      const SurfaceModel m = facade(rng, mirror);
      const double d = depth * rng.uniform(0.7, 1.0) - setback;
      parts::add_box(w, rng, cx + nx * (setback + 0.5 * d), cy + ny * (setback + 0.5 * d),
                     std::atan2(uy, ux), front, d, m, SegmentKind::wall, mirror);
      // Façade details: window frames, drainpipes, balconies, shop signs.
      const double fx = cx + nx * (setback - 0.12), fy = cy + ny * (setback - 0.12);
      for (double e = rng.uniform(0.3, 1.5); e < front - 0.3; e += rng.uniform(1.2, 3.0)) {
        const double o = e - 0.5 * front;
        parts::add_pole(w, rng, fx + ux * o, fy + uy * o, rng.uniform(-2.0, 8.0), false);
      }
      if (setback > 1.2 && rng.bernoulli(0.4)) {
        const double hx = cx + nx * 0.6, hy = cy + ny * 0.6;
        parts::add_hedge(w, rng, hx - ux * 0.45 * front, hy - uy * 0.45 * front,
                         hx + ux * 0.45 * front, hy + uy * 0.45 * front, 0.6);
      }
    }
    t += front + (rng.bernoulli(0.25) ? rng.uniform(2.0, 6.0) : 0.0);  // an alley now and then
  }
}

void fill_block(World& w, Xoshiro256pp& rng, double x0, double y0, double x1, double y1) {
  const double width = x1 - x0, height = y1 - y0;
  if (width < 20.0 || height < 20.0) return;
  if (rng.bernoulli(0.07)) {
    // A small park: trees and hedges.
    parts::add_hedge(w, rng, x0, y0 + 0.5, x1, y0 + 0.5, 0.8);
    parts::add_hedge(w, rng, x0, y1 - 0.5, x1, y1 - 0.5, 0.8);
    for (int n = static_cast<int>(width * height / 250.0); n > 0; --n) {
      const double radius = rng.uniform(2.0, 4.0), y = rng.uniform(y0 + 3, y1 - 3),
                   x = rng.uniform(x0 + 3, x1 - 3);
      parts::add_tree(w, rng, x, y, radius);
    }
    return;
  }
  const double ds = rng.uniform(10.0, std::min(24.0, 0.45 * height));
  const double dn = rng.uniform(10.0, std::min(24.0, 0.45 * height));
  const double dw = rng.uniform(10.0, std::min(24.0, 0.45 * width));
  const double de = rng.uniform(10.0, std::min(24.0, 0.45 * width));
  fill_block_side(w, rng, x0, y0, x1, y0, ds);            // south side, interior north
  fill_block_side(w, rng, x1, y1, x0, y1, dn);            // north side
  fill_block_side(w, rng, x0, y1 - dn, x0, y0 + ds, dw);  // west side (interior east)
  fill_block_side(w, rng, x1, y0 + ds, x1, y1 - dn, de);  // east side
}

}  // namespace

Trajectory build_urban(const SceneRequest& request, World& world) {
  const std::uint64_t seed = request.seed;
  const int count = static_cast<int>(std::ceil(request.route_length_m / 65.0)) + 6;
  const Grid grid{StreetAxis(stream_seed(seed, Stream::route, 1), count),
                  StreetAxis(stream_seed(seed, Stream::route, 2), count)};
  Xoshiro256pp route_rng(stream_seed(seed, Stream::route));
  std::vector<Stop> stops;
  Route route = urban_route(grid, route_rng, request.route_length_m, stops);

  // Everything within sensor range of the route (plus a margin for the
  // parallax of a scan) is generated.
  constexpr double kReach = 200.0;
  std::vector<std::pair<double, double>> samples;
  for (double s = -kReach; s <= route.length() + kReach; s += 15.0) {
    const io::Pose2 p = route.pose_at(s);
    samples.emplace_back(p.x, p.y);
  }
  const auto near_route = [&](double x0, double y0, double x1, double y1) {
    for (const auto& [x, y] : samples) {
      const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
      if (dx * dx + dy * dy < kReach * kReach) return true;
    }
    return false;
  };

  const int n = count - 1;
  std::set<std::tuple<int, int, int>> furnished;
  for (int i = -n; i < n; ++i)
    for (int k = -n; k < n; ++k) {
      const double bx0 = grid.x.pos(i) + grid.x.half(i),
                   bx1 = grid.x.pos(i + 1) - grid.x.half(i + 1);
      const double by0 = grid.y.pos(k) + grid.y.half(k),
                   by1 = grid.y.pos(k + 1) - grid.y.half(k + 1);
      if (!near_route(bx0, by0, bx1, by1)) continue;
      Xoshiro256pp rng(stream_seed(seed, Stream::world,
                                   hash_combine(static_cast<std::uint64_t>(i + 4096),
                                                static_cast<std::uint64_t>(k + 4096))));
      fill_block(world, rng, bx0, by0, bx1, by1);
      // The four streets around the block, each furnished once (both sides).
      const std::tuple<int, int, int> edges[4] = {
          {0, i, k}, {0, i, k + 1}, {1, i, k}, {1, i + 1, k}};
      for (const auto& e : edges) {
        if (!furnished.insert(e).second) continue;
        const auto [vertical, ei, ek] = e;
        Xoshiro256pp er(
            stream_seed(seed, Stream::world,
                        hash_combine(0xed6e000000ULL + static_cast<std::uint64_t>(vertical),
                                     hash_combine(static_cast<std::uint64_t>(ei + 4096),
                                                  static_cast<std::uint64_t>(ek + 4096)))));
        const bool trees = er.bernoulli(0.45), parking = er.bernoulli(0.75);
        if (vertical == 0) {  // horizontal street k between vertical streets i and i+1
          const double y = grid.y.pos(ek), half = grid.y.half(ek);
          const double xa = grid.x.pos(ei) + grid.x.half(ei),
                       xb = grid.x.pos(ei + 1) - grid.x.half(ei + 1);
          furnish_street_side(world, er, {xa, y, xb, y, 0.0, 1.0, half}, trees, parking);
          furnish_street_side(world, er, {xa, y, xb, y, 0.0, -1.0, half},
                              trees && er.bernoulli(0.7), parking);
        } else {  // vertical street i between horizontal streets k and k+1
          const double x = grid.x.pos(ei), half = grid.x.half(ei);
          const double ya = grid.y.pos(ek) + grid.y.half(ek),
                       yb = grid.y.pos(ek + 1) - grid.y.half(ek + 1);
          furnish_street_side(world, er, {x, ya, x, yb, 1.0, 0.0, half}, trees, parking);
          furnish_street_side(world, er, {x, ya, x, yb, -1.0, 0.0, half},
                              trees && er.bernoulli(0.7), parking);
        }
      }
    }

  // Pavement, kerbs and litter: a weak textured ground return.
  world.ground = GroundModel{12.0f, 5.0f, 1.5f, 1.5f, 8.0f};

  // Traffic on the ego route: oncoming cars in the other lane, sometimes a
  // car ahead at the cruise speed (never closer, the ego never goes faster).
  world.lanes.push_back(route);
  Xoshiro256pp traffic(stream_seed(seed, Stream::traffic));
  const double cruise = request.speed_mps;
  const double reach = route.length() + 1.3 * std::max(cruise, 6.0) * request.duration_s;
  for (double s = traffic.uniform(30.0, 120.0); s < reach; s += traffic.uniform(45.0, 150.0)) {
    MovingVehicle v;
    v.lane = 0;
    v.lateral = -2.0 * kLane;
    v.s0 = s;
    v.speed = -std::max(cruise, 6.0) * traffic.uniform(0.8, 1.15);
    v.length = traffic.uniform(3.9, 4.9);
    v.width = traffic.uniform(1.7, 1.9);
    v.body = parts::car_body();
    world.vehicles.push_back(v);
  }
  if (traffic.bernoulli(0.5)) {
    MovingVehicle v;
    v.lane = 0;
    v.s0 = traffic.uniform(25.0, 45.0);
    v.speed = cruise;
    v.body = parts::car_body();
    world.vehicles.push_back(v);
  }
  return Trajectory(std::move(route), cruise, std::move(stops), MotionLimits{1.5, 2.0, 2.5});
}

}  // namespace bfar::sim::detail
