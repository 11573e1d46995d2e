#include "bfar/core/scan.hpp"

#include <bit>
#include <cmath>
#include <numbers>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar {

double evenly_spaced_angle(std::size_t index, std::size_t azimuths) noexcept {
  return 2.0 * std::numbers::pi * static_cast<double>(index) / static_cast<double>(azimuths);
}

template <class T>
Scan<T> Scan<T>::zeros(std::size_t azimuths, std::size_t bins, double resolution_m) {
  Scan<T> scan;
  scan.azimuths = azimuths;
  scan.bins = bins;
  scan.data.assign(azimuths * bins, T{0});
  scan.timestamps_us.assign(azimuths, 0);
  scan.angles_rad.resize(azimuths);
  for (std::size_t a = 0; a < azimuths; ++a) scan.angles_rad[a] = evenly_spaced_angle(a, azimuths);
  scan.valid.assign(azimuths, 1);
  scan.resolution_m = resolution_m;
  return scan;
}

template <class T>
void validate_view(const ScanView<T>& scan) {
  const auto metadata = [&](std::size_t size, const char* name) {
    if (size != 0 && size != scan.azimuths)
      throw InputError("scan." + std::string(name) + " has " + std::to_string(size) +
                       " entries for " + std::to_string(scan.azimuths) + " azimuths");
  };
  if (scan.azimuths * scan.bins != 0 && scan.data == nullptr)
    throw InputError("scan.data is null for a " + std::to_string(scan.azimuths) + " x " +
                     std::to_string(scan.bins) + " scan");
  if (scan.stride != 0 && scan.stride < scan.bins)
    throw InputError("scan.stride = " + std::to_string(scan.stride) + " is less than bins = " +
                     std::to_string(scan.bins));
  metadata(scan.timestamps_us.size(), "timestamps_us");
  metadata(scan.angles_rad.size(), "angles_rad");
  metadata(scan.valid.size(), "valid");
  if (!(scan.resolution_m > 0.0) || !std::isfinite(scan.resolution_m))
    throw InputError("scan.resolution_m = " + std::to_string(scan.resolution_m) +
                     " must be positive and finite");
  if (!std::isfinite(scan.range_offset_m))
    throw InputError("scan.range_offset_m is not finite");
}

void check_finite(const ScanViewF32& scan) {
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    const float* row = scan.row(a);
    // Each row first without a branch per cell (a loop the compiler
    // vectorizes: all exponent bits set is inf or NaN), then, only where
    // that finds one, the first such cell for the message.
    std::uint32_t all_ones = 0;
    for (std::size_t i = 0; i < scan.bins; ++i)
      all_ones |= static_cast<std::uint32_t>((std::bit_cast<std::uint32_t>(row[i]) & 0x7F800000u) == 0x7F800000u);
    if (all_ones == 0) continue;
    for (std::size_t i = 0; i < scan.bins; ++i)
      if (!std::isfinite(row[i]))
        throw InputError("scan cell (azimuth " + std::to_string(a) + ", bin " + std::to_string(i) +
                         ") is " + std::to_string(row[i]) + "; float scans must be finite");
  }
}

template struct Scan<std::uint8_t>;
template struct Scan<float>;
template void validate_view(const ScanView<std::uint8_t>&);
template void validate_view(const ScanView<float>&);

}  // namespace bfar
