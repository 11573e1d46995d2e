// Reading one scan file of any supported dataset (what `bfar detect` takes):
// Oxford, Boreas (incl. Boreas-RT), MulRan and RADIATE radar PNGs and 2-D .npy
// arrays, with the format decided from the file's content and its folder.
//
// Automatic choice (explicit formats skip it; the content must still fit):
//   1. The first bytes: "\x93NUMPY" is npy, the PNG signature a radar PNG;
//      anything else is an error.
//   2. The folder: a PNG in .../polar/ is MulRan, in .../Navtech_Polar/
//      RADIATE, in <root>/radar/ Boreas when <root> has applanix/ or is named
//      boreas-YYYY-MM-DD-HH-MM, else Oxford.
//   3. Otherwise the image size: 400 columns x 3360 rows is MulRan, 400 x 576
//      RADIATE (both transposed, no metadata); an Oxford-row image with 3360
//      or 6848 bins is Boreas; anything else is Oxford's layout (any size).
// Boreas: the preset is chosen by the acquisition time (the file name's µs
// stamp, else the first azimuth's stamp) and the bin count (dataset_preset.hpp).
// MulRan: the file name's ns stamp dates the azimuths; RADIATE file names are
// frame numbers, so its azimuth stamps are offsets from 0 within the sweep.
//
// Errors: bfar::IoError naming the file (unknown content, not the explicit
// format, decoding errors of dataset_scan.hpp / npy.hpp, "has N bins,
// expected M"); ConfigError for a bad format name or resolution.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "bfar/io/scan_file.hpp"

namespace bfar::io {

enum class AnyScanFormat { automatic, oxford, boreas, mulran, radiate, npy };

/// "auto", "oxford", "boreas", "mulran", "radiate" or "npy".
const char* to_string(AnyScanFormat format) noexcept;
/// Parses those names. Throws ConfigError (field "format").
AnyScanFormat parse_any_scan_format(std::string_view text);

struct AnyScanOptions {
  AnyScanFormat format = AnyScanFormat::automatic;
  std::optional<double> resolution_m = std::nullopt;  ///< overrides the preset (npy: default 0.0438)
  std::optional<std::size_t> expected_bins = std::nullopt;  ///< reject another bin count
};

struct AnyScanFile {
  AnyScan scan;
  AnyScanFormat format = AnyScanFormat::npy;  ///< the format used (never automatic)
  std::string preset;                         ///< the dataset preset's name; "npy" for .npy
};

AnyScanFile read_any_scan(const std::filesystem::path& path, const AnyScanOptions& options = {});

/// read_any_scan on the bytes of the file at `path` (the fuzz targets call
/// it): `path` still names the file in errors and gives the folder and the
/// file-name stamp of the automatic choice, but it is not read.
AnyScanFile decode_any_scan(std::span<const std::uint8_t> bytes, const std::filesystem::path& path,
                            const AnyScanOptions& options = {});

}  // namespace bfar::io
