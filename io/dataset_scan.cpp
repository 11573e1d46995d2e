#include "bfar/io/dataset_scan.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_gray.hpp"
#include "bfar/io/reader_text.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

using detail::load_le;

namespace fs = std::filesystem;

constexpr double kFullTurnRad = 2.0 * std::numbers::pi;

void check_preset(const DatasetPreset& preset) {
  if (!(preset.resolution_m > 0.0) || !std::isfinite(preset.resolution_m))
    throw ConfigError("resolution_m", number_text(preset.resolution_m),
                      "must be positive and finite");
  if (!std::isfinite(preset.range_offset_m))
    throw ConfigError("range_offset_m", number_text(preset.range_offset_m), "must be finite");
  if (preset.azimuths == 0)
    throw ConfigError("azimuths", "0", "a preset needs at least one azimuth per rotation");
  if (preset.encoder_counts <= 0)
    throw ConfigError("encoder_counts", std::to_string(preset.encoder_counts), "must be positive");
}

// -θ wrapped into [0, 2π): the MulRan convention of dataset_preset.hpp.
double negated(double angle) {
  const double turned = kFullTurnRad - angle;
  return turned >= kFullTurnRad ? turned - kFullTurnRad : turned;
}

void apply_sweep(ScanU8& scan, SweepDirection sweep) {
  if (sweep == SweepDirection::negated)
    for (double& angle : scan.angles_rad) angle = negated(angle);
}

// Navtech rows whose byte 10 is not a valid flag (Boreas-RT): decoded here
// because read_oxford_png keeps only "== 255" of that byte.
DatasetScan decode_chirp_rows(std::span<const std::uint8_t> bytes, const std::string& name,
                              const DatasetPreset& preset) {
  const GrayImage image = decode_gray_png(bytes, name);
  if (image.width <= kOxfordMetadataColumns)
    throw IoError(name, "is " + std::to_string(image.width) +
                                     " pixels wide: too narrow for the " +
                                     std::to_string(kOxfordMetadataColumns) + " metadata columns");
  DatasetScan out;
  ScanU8& scan = out.scan;
  scan.azimuths = image.height;
  scan.bins = image.width - kOxfordMetadataColumns;
  scan.data.resize(scan.azimuths * scan.bins);
  scan.timestamps_us.resize(scan.azimuths);
  scan.angles_rad.resize(scan.azimuths);
  scan.valid.assign(scan.azimuths, 1);
  out.chirp.resize(scan.azimuths);
  const double counts = preset.encoder_counts;
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    const std::uint8_t* row = image.pixels.data() + a * image.width;
    scan.timestamps_us[a] = static_cast<std::int64_t>(load_le(row, 8));
    scan.angles_rad[a] = static_cast<double>(load_le(row + 8, 2)) / counts * kFullTurnRad;
    out.chirp[a] = row[10];
    std::memcpy(scan.row(a), row + kOxfordMetadataColumns, scan.bins);
  }
  return out;
}

DatasetScan decode_navtech_rows(std::span<const std::uint8_t> bytes, const std::string& name,
                                const DatasetPreset& preset) {
  if (preset.flag_byte == FlagByte::chirp) return decode_chirp_rows(bytes, name, preset);
  OxfordReadOptions options;
  options.resolution_m = preset.resolution_m;
  options.range_offset_m = preset.range_offset_m;
  DatasetScan out{decode_oxford_png(bytes, name, options), {}};
  if (preset.encoder_counts != kOxfordEncoderCounts)
    for (double& angle : out.scan.angles_rad)
      angle = angle * kOxfordEncoderCounts / preset.encoder_counts;
  return out;
}

// dst[a][b] = src[b][a] for a src of `rows` x `cols`, in tiles so both sides
// stay in cache (a MulRan image is 3360 x 400).
void transpose(const std::uint8_t* src, std::size_t rows, std::size_t cols, std::uint8_t* dst) {
  constexpr std::size_t kTile = 64;
  for (std::size_t r0 = 0; r0 < rows; r0 += kTile)
    for (std::size_t c0 = 0; c0 < cols; c0 += kTile) {
      const std::size_t r1 = std::min(rows, r0 + kTile), c1 = std::min(cols, c0 + kTile);
      for (std::size_t c = c0; c < c1; ++c)
        for (std::size_t r = r0; r < r1; ++r) dst[c * rows + r] = src[r * cols + c];
    }
}

DatasetScan decode_range_rows(std::span<const std::uint8_t> bytes, const std::string& name,
                              const DatasetPreset& preset, std::int64_t stamp_us) {
  GrayImage image = decode_gray_png(bytes, name);
  DatasetScan out;
  ScanU8& scan = out.scan;
  if (image.width == preset.azimuths) {
    scan.azimuths = image.width;
    scan.bins = image.height;
    scan.data.resize(scan.azimuths * scan.bins);
    transpose(image.pixels.data(), image.height, image.width, scan.data.data());
  } else if (image.height == preset.azimuths) {
    scan.azimuths = image.height;
    scan.bins = image.width;
    scan.data = std::move(image.pixels);
  } else {
    throw IoError(name, "is " + std::to_string(image.width) + " x " +
                                     std::to_string(image.height) + " pixels: expected " +
                                     std::to_string(preset.azimuths) +
                                     " azimuth columns (range rows x azimuths)");
  }
  scan.timestamps_us.resize(scan.azimuths);
  scan.angles_rad.resize(scan.azimuths);
  scan.valid.assign(scan.azimuths, 1);
  // Azimuth a at start + a P / n, the start placed so that the stamp is the
  // preset's instant (first azimuth, middle, or the end of the sweep).
  const auto n = static_cast<std::int64_t>(scan.azimuths);
  const std::int64_t period = preset.rotation_period_us;
  const std::int64_t start = preset.stamp_instant == StampInstant::end_of_sweep ? stamp_us - period
                             : preset.stamp_instant == StampInstant::middle_azimuth
                                 ? stamp_us - (n / 2 - 1) * period / n
                                 : stamp_us;
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    scan.timestamps_us[a] = start + static_cast<std::int64_t>(a) * period / n;
    scan.angles_rad[a] = evenly_spaced_angle(a, scan.azimuths);
  }
  return out;
}

}  // namespace

DatasetScan read_dataset_png(const fs::path& path, const DatasetPreset& preset,
                             std::int64_t stamp_us) {
  check_preset(preset);
  return decode_dataset_png(read_file_bytes(path), path.string(), preset, stamp_us);
}

DatasetScan decode_dataset_png(std::span<const std::uint8_t> bytes, const std::string& name,
                               const DatasetPreset& preset, std::int64_t stamp_us) {
  check_preset(preset);
  DatasetScan out = preset.layout == RowLayout::navtech_rows
                        ? decode_navtech_rows(bytes, name, preset)
                        : decode_range_rows(bytes, name, preset, stamp_us);
  out.scan.resolution_m = preset.resolution_m;
  out.scan.range_offset_m = preset.range_offset_m;
  apply_sweep(out.scan, preset.sweep);
  return out;
}

}  // namespace bfar::io
