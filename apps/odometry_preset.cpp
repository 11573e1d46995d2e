#include "bfar/apps/odometry_preset.hpp"

namespace bfar::cli {

odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format) {
  const char* dataset = format == io::DatasetFormat::mulran   ? "mulran"
                        : format == io::DatasetFormat::boreas ? "boreas"
                                                              : "oxford";
  odometry::OdometryConfig c = odometry::preset(preset, dataset);
  c.features.reverse_sweep = false;
  return c;
}

}  // namespace bfar::cli
