// Whole 8-bit grayscale PNG images, for the dataset layouts that are not
// Oxford's metadata rows (MulRan and RADIATE range-row images) or whose flag
// byte means something else (Boreas-RT), the image size from the header
// alone (dataset detection reads it without decoding a scan), and the writer
// that produces such images (tests, simulators, converters).
//
// The bytes must come back exactly as stored: images with a bit depth other
// than 8, colour, alpha or palette images, and a gAMA chunk more than 2 %
// away from sRGB's 0.45455 (which libpng's simplified API would
// gamma-correct) are refused rather than silently converted.
//
// Errors: bfar::IoError(path, problem) for a missing, empty, non-PNG,
// truncated or corrupt file (keeping libpng's message), a PNG that is not
// 8-bit grayscale (saying what it is) or one of absurd size. The writer
// throws InputError for an empty or inconsistent image and IoError naming the
// file when it cannot be written; it is atomic (atomic_file.hpp). Thread-safe
// (no shared state); each call allocates the returned pixels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace bfar::io {

struct GrayImage {
  std::size_t width = 0;   ///< columns
  std::size_t height = 0;  ///< rows
  std::vector<std::uint8_t> pixels;  ///< height rows of width bytes, packed
};

struct PngSize {
  std::size_t width = 0;
  std::size_t height = 0;
};

/// Decodes an 8-bit grayscale PNG.
GrayImage read_gray_png(const std::filesystem::path& path);

/// Decodes the bytes of an 8-bit grayscale PNG file (what read_gray_png does
/// after reading the file; the fuzz targets call it); errors name `name`.
GrayImage decode_gray_png(std::span<const std::uint8_t> bytes, const std::string& name);

/// Width and height from the IHDR chunk (reads the first 24 bytes only).
/// Throws IoError naming `path` for a missing, empty or non-PNG file or a
/// header too short to hold IHDR.
PngSize read_png_size(const std::filesystem::path& path);

/// read_png_size on a file's first bytes (at least 26 for a valid header);
/// errors name `name`.
PngSize png_size_of(std::span<const std::uint8_t> head, const std::string& name);

/// Writes `image` as an 8-bit grayscale PNG, atomically.
void write_gray_png(const std::filesystem::path& path, const GrayImage& image);

}  // namespace bfar::io
