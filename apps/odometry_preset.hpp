// The odometry parameters the commands run a dataset sequence with.
#pragma once

#include <string>

#include "bfar/io/dataset_preset.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::cli {

/// The odometry preset `preset` (cfear1|cfear2|cfear3) with the dataset
/// variant of `format`. The readers already apply the dataset's sweep
/// direction (io/dataset_preset.hpp), so the odometry must not mirror the
/// angles again: reverse_sweep is off. Throws ConfigError for an unknown preset.
odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format);

}  // namespace bfar::cli
