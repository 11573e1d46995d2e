#include "bfar/sim/scenario.hpp"

#include <string>

#include "bfar/core/error.hpp"

namespace bfar::sim {

std::string_view scenario_name(Scenario scenario) noexcept {
  switch (scenario) {
    case Scenario::urban:
      return "urban";
    case Scenario::highway:
      return "highway";
    case Scenario::open:
      return "open";
    case Scenario::tunnel:
      return "tunnel";
  }
  return "urban";
}

Scenario parse_scenario(std::string_view name) {
  for (const Scenario s : kAllScenarios)
    if (scenario_name(s) == name) return s;
  throw ConfigError("scenario", std::string(name), "expected urban, highway, open or tunnel");
}

double default_speed_mps(Scenario scenario) noexcept {
  switch (scenario) {
    case Scenario::urban:
      return 8.0;
    case Scenario::highway:
      return 22.0;
    case Scenario::open:
      return 12.0;
    case Scenario::tunnel:
      return 15.0;
  }
  return 8.0;
}

}  // namespace bfar::sim
