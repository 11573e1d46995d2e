#include "bfar/core/detections.hpp"

#include <limits>

namespace bfar {

void Detections::reset(std::size_t azimuth_count, std::size_t bin_count,
                       const OutputRequest& request) {
  azimuths = azimuth_count;
  bins = bin_count;
  points.clear();
  const std::size_t cells = azimuth_count * bin_count;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (request.mask) mask.assign(cells, 0); else mask.clear();
  if (request.threshold) threshold.assign(cells, nan); else threshold.clear();
  if (request.noise) noise.assign(cells, nan); else noise.clear();
}

}  // namespace bfar
