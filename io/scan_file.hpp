// Reading one scan from a file of either supported format: an Oxford Radar
// RobotCar polar PNG (see oxford_png.hpp) or a 2-D NumPy .npy array (see
// npy.hpp).
//
// Errors: bfar::IoError naming the file (missing, unreadable, unknown or
// malformed content, wrong number of bins); bfar::ConfigError for invalid
// options. Reading never modifies anything on disk.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "bfar/core/scan.hpp"

namespace bfar::io {

/// A scan of either element type, as read from a file: Oxford PNGs are always
/// uint8, .npy files keep their stored dtype.
using AnyScan = std::variant<ScanU8, ScanF32>;

enum class ScanFormat {
  automatic,  ///< decided by the file's first bytes, never by its extension
  oxford,     ///< Oxford Radar RobotCar polar PNG
  npy,        ///< NumPy .npy, 2-D (azimuths, bins), uint8 or float32
};

/// Parses "auto", "oxford" or "npy". Throws ConfigError (field "format").
ScanFormat parse_scan_format(std::string_view text);

/// The spelling parse_scan_format accepts: "auto", "oxford" or "npy".
const char* to_string(ScanFormat format) noexcept;

struct ScanReadOptions {
  ScanFormat format = ScanFormat::automatic;
  double resolution_m = 0.0438;  ///< metres per range bin (from the dataset preset)
  std::optional<std::size_t> expected_bins;  ///< reject scans with another bin count
};

/// Reads one scan. With ScanFormat::automatic the format is picked from the
/// content: the PNG signature means Oxford, "\x93NUMPY" means .npy; anything
/// else throws IoError "unknown scan format (expected an Oxford radar PNG or a
/// .npy file)". With an explicit format the file must be of that format.
/// Throws IoError naming `path` (see read_oxford_png and read_npy_scan for
/// the details; a bin count other than expected_bins reads "has N bins,
/// expected M"), ConfigError for a resolution that is not positive and finite.
AnyScan read_scan(const std::filesystem::path& path, const ScanReadOptions& options = {});

/// read_scan on the bytes of a file (the fuzz targets call it); errors name
/// `name`.
AnyScan decode_scan(std::span<const std::uint8_t> bytes, const std::string& name,
                    const ScanReadOptions& options = {});

}  // namespace bfar::io
