#include "bfar/sim/scene.hpp"

#include <cmath>

#include "bfar/core/error.hpp"
#include "bfar/sim/random.hpp"

namespace bfar::sim {
namespace {

void require_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    throw ConfigError(field, number_text(value), "must be finite and > 0");
}

}  // namespace

Scene build_scene(const SceneRequest& request) {
  require_positive("route_length_m", request.route_length_m);
  require_positive("duration_s", request.duration_s);
  require_positive("speed_mps", request.speed_mps);
  Scene scene;
  scene.world.texture_seed = stream_seed(request.seed, Stream::world, 0x9e0);
  switch (request.scenario) {
    case Scenario::urban:
      scene.trajectory = detail::build_urban(request, scene.world);
      break;
    case Scenario::highway:
      scene.trajectory = detail::build_highway(request, scene.world);
      break;
    case Scenario::open:
      scene.trajectory = detail::build_open(request, scene.world);
      break;
    case Scenario::tunnel:
      scene.trajectory = detail::build_tunnel(request, scene.world);
      break;
  }
  scene.world.build_index();
  return scene;
}

}  // namespace bfar::sim
