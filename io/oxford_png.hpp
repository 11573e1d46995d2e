// Oxford Radar RobotCar polar scans (<seq>/radar/<timestamp>.png), also the
// row layout of Boreas: an 8-bit grayscale PNG with one row per azimuth,
//   columns 0-7   int64 little-endian timestamp (microseconds),
//   columns 8-9   uint16 little-endian encoder count (angle = count / 5600 * 2 pi),
//   column  10    valid flag (255 = measured, anything else = not),
//   columns 11-   uint8 range bins.
// Uses libpng's simplified API (no setjmp/longjmp crosses this code).
//
// Errors: read_oxford_png throws bfar::IoError(path, problem) for a missing,
// empty, non-PNG, truncated or corrupt file (libpng's message is kept), a
// PNG that is not 8-bit grayscale (saying what it is), one too narrow for the
// metadata columns, or one whose size differs from the expected one; and
// bfar::ConfigError for invalid options. Because the simplified API would
// silently change the bytes of some valid PNGs, it also refuses those rather
// than return altered metadata: bit depths below 8 (which it expands) and a
// gAMA chunk more than 2 % away from sRGB's 0.45455 (which it gamma-corrects).
// write_oxford_png throws InputError for an inconsistent scan and IoError
// naming the file when it cannot be written; it is atomic (see
// atomic_file.hpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "bfar/core/scan.hpp"

namespace bfar::io {

/// Encoder counts per revolution of the Navtech sensors.
inline constexpr int kOxfordEncoderCounts = 5600;
/// Columns before the range bins: timestamp (8), encoder count (2), valid flag (1).
inline constexpr std::size_t kOxfordMetadataColumns = 11;

struct OxfordReadOptions {
  std::optional<std::size_t> expected_bins;      ///< e.g. 3768 for Oxford; unchecked if empty
  std::optional<std::size_t> expected_azimuths;  ///< e.g. 400; unchecked if empty
  double resolution_m = 0.0438;  ///< metres per bin: a dataset preset value (the SDK uses 0.0432)
  double range_offset_m = 0.0;
};

/// Reads one scan: per-azimuth timestamps, angles from the encoder counts,
/// valid flags (1 where the flag byte is 255) and the bins. Throws IoError
/// naming `path` ("file does not exist", "file is empty", "not a PNG file",
/// "cannot decode PNG (truncated or corrupt): <libpng>", "is RGB, expected
/// 8-bit grayscale", "too narrow for the 11 metadata columns", "has 3000
/// bins, expected 3768", ...); ConfigError for a resolution that is not
/// positive and finite or a non-finite range offset.
ScanU8 read_oxford_png(const std::filesystem::path& path, const OxfordReadOptions& options = {});

/// Decodes the bytes of such a file (what read_oxford_png does after reading
/// it; the fuzz targets call it), with the same errors naming `name`.
ScanU8 decode_oxford_png(std::span<const std::uint8_t> bytes, const std::string& name,
                         const OxfordReadOptions& options = {});

/// Writes `scan` in the layout above: encoder = llround(angle / 2 pi * 5600)
/// mod 5600 (angles in any turn), flag 255 for valid azimuths and 0 otherwise.
/// Empty metadata vectors mean timestamps 0, evenly spaced angles and all
/// valid. Resolution and range offset are not stored (they are preset values).
/// Atomic. Throws InputError for a scan with no azimuths or no bins, data or
/// metadata of the wrong size, or a non-finite angle; IoError naming `path`
/// if it cannot be written.
void write_oxford_png(const std::filesystem::path& path, const ScanU8& scan);

}  // namespace bfar::io
