// Detector options shared by every subcommand that runs a detector.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bfar/core/detector_config.hpp"

namespace bfar::cli {

struct DetectorOptions {
  std::string detector = "bfar";
  std::string estimator = "ca";
  std::string domain = "raw";
  int train = 20;
  int guard = 2;
  std::optional<int> min_train;
  std::optional<int> rank;
  std::vector<int> trim;  ///< LO HI
  std::optional<double> scale;
  std::optional<double> pfa_ub;
  double offset = 0.0;
  int k = 12;
  double z_min = 55.0;
  double min_range = 0.0;
  std::optional<double> max_range;
  /// The options that define a detector, as add_detector_options registered
  /// them (all but --min-range and --max-range).
  std::vector<std::string> defining_flags;
};

/// Where a command's detector comes from when no detector option is given.
enum class DetectorDefaults {
  options,  ///< the options' own defaults (bfar detect)
  preset,   ///< the odometry preset's detector (bfar odometry, bfar show): the
            ///< help then says so and shows no option defaults it would not use
};

/// Adds --detector, --estimator, --train, --guard, --min-train, --rank,
/// --trim, --scale | --pfa-ub, --offset, --domain, --k, --zmin,
/// --min-range, --max-range to `cmd`, bound to `options`.
void add_detector_options(CLI::App& cmd, DetectorOptions& options,
                          DetectorDefaults defaults = DetectorDefaults::options);

/// The validated config. --pfa-ub P sets the scale a with pfa_ub(a) = P for
/// the full window (mean convention); for cfar that is the Pfa. Throws
/// ConfigError naming the command-line option.
DetectorConfig to_config(const DetectorOptions& options);

/// Whether an option that defines a detector (options.defining_flags: those
/// of add_detector_options but --min-range and --max-range) was given on
/// `cmd`. Commands whose detector comes from a preset (odometry, show)
/// replace it only then.
bool detector_options_given(const CLI::App& cmd, const DetectorOptions& options);

/// to_config(options) when detector_options_given(cmd, options), else nullopt (keep the
/// preset's detector). Throws what to_config throws.
std::optional<DetectorConfig> custom_detector(const CLI::App& cmd, const DetectorOptions& options);

/// The option that sets field `field` of DetectorConfig or of the threshold
/// math ("train" -> "--train", "noise_power" -> "--noise-power"); a field
/// already named as an option ("--resample") as it is.
std::string option_for_field(const std::string& field);

}  // namespace bfar::cli
