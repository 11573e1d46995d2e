// Detector outputs, in buffers that are reused from call to call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bfar {

/// One detected cell. `value` is the stored (raw) value of the cell.
struct Detection {
  std::uint32_t azimuth = 0;
  std::uint32_t bin = 0;
  float value = 0.0f;
  bool operator==(const Detection&) const = default;
};

/// Which optional outputs a call fills.
struct OutputRequest {
  bool mask = false;       ///< uint8 0/1 per cell
  bool threshold = false;  ///< float32 T per cell, NaN where no cell was tested
  bool noise = false;      ///< float32 Z per cell, NaN where no estimate was made
};

/// Results of one scan. Vectors keep their capacity across calls, so a warm
/// Detections object makes detect() allocation-free for scans of the same
/// size. Points are ordered by azimuth, then bin.
struct Detections {
  std::size_t azimuths = 0;
  std::size_t bins = 0;
  std::vector<Detection> points;
  std::vector<std::uint8_t> mask;  ///< azimuths * bins when requested, else empty
  std::vector<float> threshold;    ///< azimuths * bins when requested, else empty
  std::vector<float> noise;        ///< azimuths * bins when requested, else empty

  /// Sizes the buffers for a scan and the request: points cleared, mask
  /// zeroed, maps filled with NaN; unrequested maps emptied (capacity kept).
  void reset(std::size_t azimuths, std::size_t bins, const OutputRequest& request);
  std::size_t count() const noexcept { return points.size(); }
};

}  // namespace bfar
