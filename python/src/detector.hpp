// The detector settings as Python passes them, shared by bfar.Detector and
// the odometry's detector override.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "bfar/core/detector_config.hpp"
#include "bindings.hpp"

namespace bfar::python {

struct DetectorSettings {
  std::string detector = "bfar", estimator = "ca", domain = "raw";
  int train = 20, guard = 2;
  std::optional<int> min_train_cells, rank;
  std::pair<int, int> trim{0, 0};
  std::optional<double> scale, pfa_ub;
  double offset = 0.0;
  int k = 12;
  double z_min = 55.0;
  double min_range = 0.0;
  std::optional<double> max_range;
};

/// Validated config; ConfigError fields use the Python keyword names.
DetectorConfig detector_config(const DetectorSettings& settings);

/// The config of a bfar.Detector object (TypeError for anything else).
const DetectorConfig& config_of(nb::handle detector);

}  // namespace bfar::python
