// Decoding one scan file of a dataset according to its preset
// (dataset_preset.hpp): Oxford/Boreas Navtech rows, Boreas-RT rows whose flag
// byte is the chirp direction, and the transposed range-row images of MulRan
// and RADIATE.
//
// What comes back, for every layout: a ScanU8 with one row per azimuth in
// acquisition order, angles in the frame convention of dataset_preset.hpp
// (the preset's sweep direction applied), per-azimuth stamps in µs, valid
// flags, and the preset's resolution and range offset.
//   * Navtech rows: stamps and encoder angles from each row's prefix; valid =
//     (byte 10 == 255), or, for FlagByte::chirp, all valid with byte 10
//     returned in `chirp`.
//   * Range rows: an image of H rows x W columns is read as W azimuths of H
//     bins when W equals the preset's azimuths (the datasets' layout), or as H
//     azimuths of W bins when only H does (an image someone saved azimuth-
//     first); a square image follows the dataset's layout. Angles are evenly
//     spaced, θ_a = 2π·a/N before the sweep direction; the file stamp is taken
//     as the start of the sweep and azimuth a is stamped
//     stamp + a·rotation_period/N (the images carry no per-azimuth times), all
//     valid.
//
// Errors: bfar::IoError naming the file (see read_oxford_png and
// read_gray_png; a range-row image with neither dimension equal to the
// preset's azimuths reads "is 512 x 300 pixels: expected 400 azimuth columns
// (range rows x azimuths)"); ConfigError for a preset whose resolution is not
// positive and finite or whose azimuth count or encoder count is zero.
// Thread-safe; allocates the returned scan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "bfar/io/dataset_preset.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::io {

struct DatasetScan {
  ScanU8 scan;
  std::vector<std::uint8_t> chirp;  ///< FlagByte::chirp: byte 10 of each azimuth row; else empty
};

/// Reads the scan at `path` with `preset`; `stamp_us` is the scan's stamp
/// from its file name or index file (used by the range-row layouts).
DatasetScan read_dataset_png(const std::filesystem::path& path, const DatasetPreset& preset,
                             std::int64_t stamp_us);

/// Decodes the bytes of such a file (what read_dataset_png does after reading
/// it; the fuzz targets call it), with the same errors naming `name`.
DatasetScan decode_dataset_png(std::span<const std::uint8_t> bytes, const std::string& name,
                               const DatasetPreset& preset, std::int64_t stamp_us);

}  // namespace bfar::io
