// Polar radar scans: an owning container and a non-owning view.
//
// A scan is row-major [azimuth][bin] (one row per azimuth), of uint8 (the
// sensors' native log-compressed format) or float32. Bin i lies at range
// (i + 0.5) * resolution_m + range_offset_m. Per-azimuth metadata is
// optional in a view: an empty span means "unknown" (timestamps), "evenly
// spaced over 2*pi" (angles) or "all valid" (valid flags).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace bfar {

/// Non-owning view of a polar scan. Cheap to copy; the viewed memory must
/// outlive it.
template <class T>
struct ScanView {
  const T* data = nullptr;
  std::size_t azimuths = 0;
  std::size_t bins = 0;
  std::size_t stride = 0;  ///< elements between rows; >= bins (0 means bins)
  std::span<const std::int64_t> timestamps_us;  ///< per azimuth, or empty
  std::span<const double> angles_rad;           ///< per azimuth, or empty
  std::span<const std::uint8_t> valid;          ///< per azimuth (0 = skip), or empty
  double resolution_m = 0.0438;
  double range_offset_m = 0.0;

  std::size_t row_stride() const noexcept { return stride == 0 ? bins : stride; }
  const T* row(std::size_t azimuth) const noexcept { return data + azimuth * row_stride(); }
  bool is_valid(std::size_t azimuth) const noexcept {
    return valid.empty() || valid[azimuth] != 0;
  }
  /// Range of the centre of bin i in metres.
  double range_of_bin(std::size_t bin) const noexcept {
    return (static_cast<double>(bin) + 0.5) * resolution_m + range_offset_m;
  }
};

using ScanViewU8 = ScanView<std::uint8_t>;
using ScanViewF32 = ScanView<float>;

/// Owning scan with full per-azimuth metadata.
template <class T>
struct Scan {
  std::size_t azimuths = 0;
  std::size_t bins = 0;
  std::vector<T> data;                      ///< azimuths * bins, row-major
  std::vector<std::int64_t> timestamps_us;  ///< azimuths entries (0 when unknown)
  std::vector<double> angles_rad;           ///< azimuths entries
  std::vector<std::uint8_t> valid;          ///< azimuths entries, 1 = measured
  double resolution_m = 0.0438;
  double range_offset_m = 0.0;

  /// Allocates a zero scan with evenly spaced angles, all azimuths valid.
  static Scan zeros(std::size_t azimuths, std::size_t bins, double resolution_m = 0.0438);

  T* row(std::size_t azimuth) noexcept { return data.data() + azimuth * bins; }
  const T* row(std::size_t azimuth) const noexcept { return data.data() + azimuth * bins; }
  T& at(std::size_t azimuth, std::size_t bin) noexcept { return data[azimuth * bins + bin]; }

  ScanView<T> view() const noexcept {
    return ScanView<T>{data.data(), azimuths,   bins,       bins,         timestamps_us,
                       angles_rad,  valid,      resolution_m, range_offset_m};
  }
};

using ScanU8 = Scan<std::uint8_t>;
using ScanF32 = Scan<float>;

/// Angle of azimuth `index` of `azimuths` evenly spaced rows: 2*pi*index/azimuths.
double evenly_spaced_angle(std::size_t index, std::size_t azimuths) noexcept;

/// Checks a view for consistency (non-null data when non-empty, stride >= bins,
/// metadata spans empty or of length `azimuths`, resolution > 0 and finite).
/// Throws InputError naming the field that is wrong.
template <class T>
void validate_view(const ScanView<T>& scan);

/// Throws InputError naming the first NaN or infinite cell (azimuth, bin).
void check_finite(const ScanViewF32& scan);

}  // namespace bfar
