#include "bfar/apps/odometry_preset.hpp"

#include "bfar/apps/cli_errors.hpp"

namespace bfar::cli {

odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format) {
  const char* dataset = format == io::DatasetFormat::mulran   ? "mulran"
                        : format == io::DatasetFormat::boreas ? "boreas"
                                                              : "oxford";
  odometry::OdometryConfig c = odometry::preset(preset, dataset);
  c.features.reverse_sweep = false;
  return c;
}

void add_preset_override_options(CLI::App& cmd, PresetOverrideOptions& o) {
  cmd.add_option("--grid-res", o.grid_res,
                 "Surface points: neighbourhood radius r in m, also the association distance "
                 "[default: the preset's; cfear1/2 3.5, cfear3 3]");
  cmd.add_option("--resample", o.resample,
                 "Surface points: sampling grid of side r / F, 1-16 [default: the preset's 1; 2-3 "
                 "lower the per-pair error at 1.8-3.3x the time]");
  cmd.add_option("--keyframe-resample", o.keyframe_resample,
                 "Keyframes' own surface points on a grid of side r / F, 1-16; 0: --resample "
                 "[default: 0; 2-3 lower the drift and the per-pair error at 1.2-1.7x the time]");
  cmd.add_option("--keyframes", o.keyframes,
                 "Keyframes registered against, s [default: the preset's; cfear1 1, cfear2 3, "
                 "cfear3 4]");
  cmd.add_option("--cost", o.cost,
                 "Registration residual: p2l | p2d | p2p [default: the preset's; cfear1/2 p2l, "
                 "cfear3 p2p]");
}

odometry::OdometryConfig odometry_config_for(const std::string& preset,
                                             const PresetOverrideOptions& o,
                                             io::DatasetFormat format) {
  odometry::OdometryConfig config = odometry_preset_for(preset, format);
  odometry::PresetOverrides overrides;
  overrides.grid_resolution_m = o.grid_res;
  overrides.resample_factor = o.resample;
  overrides.keyframe_resample_factor = o.keyframe_resample;
  overrides.window_size = o.keyframes;
  if (o.cost) overrides.cost = odometry::parse_cost(*o.cost, "--cost");
  with_options(FieldOptions{{"grid_resolution_m", "--grid-res"},
                            {"resample_factor", "--resample"},
                            {"keyframe_resample_factor", "--keyframe-resample"},
                            {"window_size", "--keyframes"}},
               [&] { odometry::apply(overrides, config); });
  return config;
}

}  // namespace bfar::cli
