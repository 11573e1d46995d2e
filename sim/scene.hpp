// A scenario's scene: the world and the vehicle's trajectory through it,
// generated procedurally from a seed (scenario.hpp lists what each holds).
//
// build_scene() makes a route of at least `route_length_m` metres, a speed
// profile at `speed_mps` cruise (stops at some urban intersections, slower
// turns), the world within sensor range of the whole route, and traffic
// for `duration_s` seconds. The vehicle frame is x forward, y left, z up,
// and the sensor frame is the vehicle frame.
//
// Determinism: the result is a pure function of the request.
// Errors: ConfigError for a route length, duration or speed that is not
// finite and positive (field "route_length_m", "duration_s", "speed_mps").
// Thread-safe (no shared state).
#pragma once

#include <cstdint>
#include <numbers>

#include "bfar/sim/scenario.hpp"
#include "bfar/sim/trajectory.hpp"
#include "bfar/sim/world.hpp"

namespace bfar::sim {

struct SceneRequest {
  Scenario scenario = Scenario::urban;
  std::uint64_t seed = 1;
  double route_length_m = 500.0;
  double duration_s = 60.0;
  double speed_mps = 8.0;
};

struct Scene {
  World world;  ///< indexed (build_index() done)
  Trajectory trajectory;
};

Scene build_scene(const SceneRequest& request);

namespace detail {

/// pi, for the scene builders (scene_*.cpp).
inline constexpr double kPi = std::numbers::pi;
// One builder per scenario (scene_<name>.cpp); each fills world and returns
// the trajectory. `world.lanes[0]` is the ego route when traffic uses it.
Trajectory build_urban(const SceneRequest& request, World& world);
Trajectory build_highway(const SceneRequest& request, World& world);
Trajectory build_open(const SceneRequest& request, World& world);
Trajectory build_tunnel(const SceneRequest& request, World& world);
}  // namespace detail

}  // namespace bfar::sim
