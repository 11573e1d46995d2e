// The odometry parameters the commands run a dataset sequence with: a
// published preset, and CFEAR's Table I parameters (r, f, s, cost) the user
// may set on top of it (--grid-res, --resample, --keyframes, --cost), with
// the keyframes' own sampling grid (--keyframe-resample).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "bfar/io/dataset_preset.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::cli {

/// The odometry preset `preset` (cfear1|cfear2|cfear3) with the dataset
/// variant of `format`. The readers already apply the dataset's sweep
/// direction (io/dataset_preset.hpp), so the odometry must not mirror the
/// angles again: reverse_sweep is off. Throws ConfigError for an unknown preset.
odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format);

/// The values of --grid-res, --resample, --keyframe-resample, --keyframes and
/// --cost (unset: the preset's).
struct PresetOverrideOptions {
  std::optional<double> grid_res;
  std::optional<double> resample;
  std::optional<double> keyframe_resample;
  std::optional<int> keyframes;
  std::optional<std::string> cost;
};

/// Adds the five options to `cmd`, bound to `options`.
void add_preset_override_options(CLI::App& cmd, PresetOverrideOptions& options);

/// odometry_preset_for(preset, format) with the options applied
/// (odometry::apply, validated); a ConfigError names the command-line
/// option (e.g. "--resample") and its value.
odometry::OdometryConfig odometry_config_for(const std::string& preset,
                                             const PresetOverrideOptions& options,
                                             io::DatasetFormat format);

}  // namespace bfar::cli
