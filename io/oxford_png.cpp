#include "bfar/io/oxford_png.hpp"

#include <png.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/png_decoder.hpp"
#include "bfar/io/png_encode.hpp"
#include "bfar/io/png_limits.hpp"
#include "bfar/io/reader_text.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

using detail::load_le;

namespace fs = std::filesystem;

// Refuse absurd sizes from a corrupt header before allocating: a real scan is
// 400 x 3779 bytes, this is over a thousand times more.
constexpr std::uint64_t kMaxImageBytes = std::uint64_t{1} << 31;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint8_t kValidFlag = 255;

[[noreturn]] void fail(const std::string& name, std::string problem) {
  throw IoError(name, std::move(problem));
}

void check_options(const OxfordReadOptions& options) {
  if (!(options.resolution_m > 0.0) || !std::isfinite(options.resolution_m))
    throw ConfigError("resolution_m", number_text(options.resolution_m),
                      "must be positive and finite");
  if (!std::isfinite(options.range_offset_m))
    throw ConfigError("range_offset_m", number_text(options.range_offset_m), "must be finite");
}

// "16-bit grayscale", "8-bit RGB", "8-bit palette-colour RGBA", ...
std::string describe_format(png_uint_32 format, int bit_depth) {
  std::string kind;
  if ((format & PNG_FORMAT_FLAG_COLOR) != 0)
    kind = (format & PNG_FORMAT_FLAG_ALPHA) != 0 ? "RGBA" : "RGB";
  else
    kind = (format & PNG_FORMAT_FLAG_ALPHA) != 0 ? "grayscale with alpha" : "grayscale";
  if ((format & PNG_FORMAT_FLAG_COLORMAP) != 0) kind = "palette-colour " + kind;
  return std::to_string(bit_depth) + "-bit " + kind;
}

// What the simplified API hides but would silently change the bytes: a bit
// depth below 8 (it expands 1/2/4-bit samples to 0..255) and a gAMA chunk far
// from sRGB (it gamma-corrects).
void check_pixel_format(const std::string& path, const png_image& image, const PngChunkFacts& facts) {
  if (image.format != PNG_FORMAT_GRAY || facts.bit_depth != 8)
    fail(path, "is " + describe_format(image.format, facts.bit_depth) +
                   ", expected 8-bit grayscale (an Oxford radar scan)");
  check_gamma_keeps_bytes(facts, path);
}

void check_size(const std::string& path, const png_image& image, const OxfordReadOptions& options) {
  const std::size_t width = image.width, height = image.height;
  if (width <= kOxfordMetadataColumns)
    fail(path, "is " + std::to_string(width) + " pixels wide: too narrow for the " +
                   std::to_string(kOxfordMetadataColumns) + " metadata columns");
  const std::size_t bins = width - kOxfordMetadataColumns;
  if (options.expected_bins && bins != *options.expected_bins)
    fail(path, "has " + std::to_string(bins) + " bins, expected " +
                   std::to_string(*options.expected_bins));
  if (options.expected_azimuths && height != *options.expected_azimuths)
    fail(path, "has " + std::to_string(height) + " azimuths, expected " +
                   std::to_string(*options.expected_azimuths));
  if (static_cast<std::uint64_t>(width) * height > kMaxImageBytes)
    fail(path, "is " + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels: too large for a radar scan");
}

void store_le(std::uint8_t* bytes, std::uint64_t value, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

ScanU8 decode_rows(const std::vector<std::uint8_t>& pixels, std::size_t width,
                   std::size_t height, const OxfordReadOptions& options) {
  ScanU8 scan;
  scan.azimuths = height;
  scan.bins = width - kOxfordMetadataColumns;
  scan.data.resize(scan.azimuths * scan.bins);
  scan.timestamps_us.resize(height);
  scan.angles_rad.resize(height);
  scan.valid.resize(height);
  scan.resolution_m = options.resolution_m;
  scan.range_offset_m = options.range_offset_m;
  for (std::size_t a = 0; a < height; ++a) {
    const std::uint8_t* row = pixels.data() + a * width;
    // Two's complement conversion is defined in C++20.
    scan.timestamps_us[a] = static_cast<std::int64_t>(load_le(row, 8));
    const auto encoder = static_cast<double>(load_le(row + 8, 2));
    // The SDK's expression, in its order: count / 5600 * 2 * pi.
    scan.angles_rad[a] = encoder / kOxfordEncoderCounts * 2.0 * std::numbers::pi;
    scan.valid[a] = row[10] == kValidFlag ? 1 : 0;
    std::memcpy(scan.row(a), row + kOxfordMetadataColumns, scan.bins);
  }
  return scan;
}

// Nearest encoder count of an angle in any turn: reduce to [0, 2 pi) first
// so llround never sees a huge value, then wrap a round-up to 5600 to 0.
std::uint16_t encoder_count(double angle_rad) {
  double turns = angle_rad / kTwoPi;
  turns -= std::floor(turns);
  const long long count = std::llround(turns * kOxfordEncoderCounts) % kOxfordEncoderCounts;
  return static_cast<std::uint16_t>(count);
}

void check_writable(const ScanU8& scan) {
  const auto sizes = [&](std::size_t size, const char* name) {
    if (size != 0 && size != scan.azimuths)
      throw InputError("write_oxford_png: scan." + std::string(name) + " has " +
                       std::to_string(size) + " entries for " + std::to_string(scan.azimuths) +
                       " azimuths");
  };
  if (scan.azimuths == 0 || scan.bins == 0)
    throw InputError("write_oxford_png: a " + std::to_string(scan.azimuths) + " x " +
                     std::to_string(scan.bins) +
                     " scan cannot be written (needs at least one azimuth and one bin)");
  if (scan.data.size() != scan.azimuths * scan.bins)
    throw InputError("write_oxford_png: scan.data has " + std::to_string(scan.data.size()) +
                     " values for " + std::to_string(scan.azimuths) + " x " +
                     std::to_string(scan.bins));
  sizes(scan.timestamps_us.size(), "timestamps_us");
  sizes(scan.angles_rad.size(), "angles_rad");
  sizes(scan.valid.size(), "valid");
  for (std::size_t a = 0; a < scan.angles_rad.size(); ++a)
    if (!std::isfinite(scan.angles_rad[a]))
      throw InputError("write_oxford_png: scan.angles_rad[" + std::to_string(a) +
                       "] is not finite");
  // PNG dimensions are 31-bit.
  constexpr std::size_t kPngMax = 0x7FFFFFFF;
  if (scan.bins > kPngMax - kOxfordMetadataColumns || scan.azimuths > kPngMax)
    throw InputError("write_oxford_png: a " + std::to_string(scan.azimuths) + " x " +
                     std::to_string(scan.bins) + " scan is too large for a PNG");
}

std::vector<std::uint8_t> encode_rows(const ScanU8& scan) {
  const std::size_t width = scan.bins + kOxfordMetadataColumns;
  std::vector<std::uint8_t> pixels(scan.azimuths * width);
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    std::uint8_t* row = pixels.data() + a * width;
    const std::int64_t timestamp = scan.timestamps_us.empty() ? 0 : scan.timestamps_us[a];
    const double angle = scan.angles_rad.empty() ? evenly_spaced_angle(a, scan.azimuths)
                                                 : scan.angles_rad[a];
    const bool valid = scan.valid.empty() || scan.valid[a] != 0;
    store_le(row, static_cast<std::uint64_t>(timestamp), 8);
    store_le(row + 8, encoder_count(angle), 2);
    row[10] = valid ? kValidFlag : 0;
    std::memcpy(row + kOxfordMetadataColumns, scan.row(a), scan.bins);
  }
  return pixels;
}

}  // namespace

ScanU8 read_oxford_png(const fs::path& path, const OxfordReadOptions& options) {
  check_options(options);
  return decode_oxford_png(read_file_bytes(path), path.string(), options);
}

ScanU8 decode_oxford_png(std::span<const std::uint8_t> bytes, const std::string& path,
                         const OxfordReadOptions& options) {
  check_options(options);
  const PngChunkFacts facts = inspect_png_chunks(bytes, path);
  PngDecoder reader(bytes, path);
  const png_image& image = reader.image();
  check_pixel_format(path, image, facts);
  check_size(path, image, options);
  const std::size_t width = image.width, height = image.height;
  check_fits_in_file(width, height, bytes.size(), path);
  return decode_rows(reader.read_gray8(), width, height, options);
}

void write_oxford_png(const fs::path& path, const ScanU8& scan) {
  check_writable(scan);
  const std::vector<std::uint8_t> pixels = encode_rows(scan);
  write_atomically(path, [&](const fs::path& temp) {
    std::string error;
    if (!write_gray8_png(temp.c_str(), pixels.data(), scan.bins + kOxfordMetadataColumns, scan.azimuths, error))
      throw IoError(temp.string(), error);
  });
}

}  // namespace bfar::io
