#include "bfar/io/any_scan.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <span>
#include <system_error>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/dataset_layout.hpp"
#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/dataset_scan.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_gray.hpp"
#include "bfar/io/reader_text.hpp"
#include "bfar/io/png_limits.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

using detail::is_dir;

namespace fs = std::filesystem;

constexpr std::array<std::uint8_t, 6> kNpyMagic = {0x93, 'N', 'U', 'M', 'P', 'Y'};
constexpr double kNpyDefaultResolution = 0.0438;

std::optional<std::int64_t> numeric_stem(const fs::path& path) {
  const std::string stem = path.stem().string();
  if (stem.empty() || stem.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (ec != std::errc() || end != stem.data() + stem.size()) return std::nullopt;
  return value;
}

AnyScanFormat from_content_magic(std::span<const std::uint8_t> head, const fs::path& path) {
  if (head.empty()) throw IoError(path.string(), "file is empty");
  if (head.size() >= kNpyMagic.size() && std::memcmp(head.data(), kNpyMagic.data(), kNpyMagic.size()) == 0)
    return AnyScanFormat::npy;
  if (head.size() >= kPngSignature.size() &&
      std::memcmp(head.data(), kPngSignature.data(), kPngSignature.size()) == 0)
    return AnyScanFormat::automatic;  // a PNG: decided below
  throw IoError(path.string(),
                "unknown scan format (expected a radar PNG of Oxford, Boreas, MulRan or RADIATE, "
                "or a .npy file)");
}

std::optional<AnyScanFormat> from_folder(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  const fs::path dir = absolute.parent_path();
  const std::string name = dir.filename().string();
  if (name == "polar") return AnyScanFormat::mulran;
  if (name == "Navtech_Polar") return AnyScanFormat::radiate;
  if (name == "radar") {
    const fs::path root = dir.parent_path();
    if (is_dir(root / "applanix") || boreas_folder_time(root.filename().string()))
      return AnyScanFormat::boreas;
    return AnyScanFormat::oxford;
  }
  return std::nullopt;
}

AnyScanFormat from_size(const PngSize& size) {
  const DatasetPreset mulran = mulran_preset(), radiate = radiate_preset();
  if (size.width == mulran.azimuths && size.height == mulran.bins) return AnyScanFormat::mulran;
  if (size.width == radiate.azimuths && size.height == radiate.bins) return AnyScanFormat::radiate;
  if (size.width > kOxfordMetadataColumns) {
    const std::size_t bins = size.width - kOxfordMetadataColumns;
    if (bins == kBoreasRtBins || bins == boreas_preset(0).bins) return AnyScanFormat::boreas;
  }
  return AnyScanFormat::oxford;
}

DatasetScan read_boreas(std::span<const std::uint8_t> bytes, const fs::path& path,
                        const std::optional<double>& resolution, std::string& preset_name) {
  const PngSize size = png_size_of(bytes, path.string());
  const std::size_t bins = size.width > kOxfordMetadataColumns ? size.width - kOxfordMetadataColumns : 0;
  std::optional<std::int64_t> unix_time;
  if (const auto stamp = numeric_stem(path)) unix_time = *stamp / 1000000;
  DatasetPreset preset = boreas_preset_for(unix_time.value_or(0), bins);
  if (resolution) preset.resolution_m = *resolution;
  DatasetScan scan = decode_dataset_png(bytes, path.string(), preset, 0);
  if (!unix_time && !scan.scan.timestamps_us.empty()) {
    // Dated by the first azimuth instead; re-decode only if the layout differs.
    DatasetPreset dated = boreas_preset_for(scan.scan.timestamps_us.front() / 1000000, bins);
    if (resolution) dated.resolution_m = *resolution;
    if (dated.flag_byte != preset.flag_byte) {
      scan = decode_dataset_png(bytes, path.string(), dated, 0);
    } else {
      scan.scan.resolution_m = dated.resolution_m;
      scan.scan.range_offset_m = dated.range_offset_m;
    }
    preset = dated;
  }
  preset_name = preset.name;
  return scan;
}

void check_bins(const fs::path& path, const AnyScan& scan, const std::optional<std::size_t>& expected) {
  if (!expected) return;
  const std::size_t bins = std::visit([](const auto& s) { return s.bins; }, scan);
  if (bins != *expected)
    throw IoError(path.string(),
                  "has " + std::to_string(bins) + " bins, expected " + std::to_string(*expected));
}

void check_resolution(const AnyScanOptions& options) {
  if (options.resolution_m && (!(*options.resolution_m > 0.0) || !std::isfinite(*options.resolution_m)))
    throw ConfigError("resolution_m", number_text(*options.resolution_m), "must be positive and finite");
}

}  // namespace

const char* to_string(AnyScanFormat format) noexcept {
  switch (format) {
    case AnyScanFormat::automatic:
      return "auto";
    case AnyScanFormat::oxford:
      return "oxford";
    case AnyScanFormat::boreas:
      return "boreas";
    case AnyScanFormat::mulran:
      return "mulran";
    case AnyScanFormat::radiate:
      return "radiate";
    case AnyScanFormat::npy:
      return "npy";
  }
  return "unknown";
}

AnyScanFormat parse_any_scan_format(std::string_view text) {
  for (const AnyScanFormat f : {AnyScanFormat::automatic, AnyScanFormat::oxford, AnyScanFormat::boreas,
                                AnyScanFormat::mulran, AnyScanFormat::radiate, AnyScanFormat::npy})
    if (text == to_string(f)) return f;
  throw ConfigError("format", std::string(text),
                    "expected one of auto, oxford, boreas, mulran, radiate, npy");
}

AnyScanFile read_any_scan(const fs::path& path, const AnyScanOptions& options) {
  check_resolution(options);
  return decode_any_scan(read_file_bytes(path), path, options);
}

AnyScanFile decode_any_scan(std::span<const std::uint8_t> bytes, const fs::path& path,
                            const AnyScanOptions& options) {
  check_resolution(options);
  AnyScanFormat format = options.format;
  if (format == AnyScanFormat::automatic) {
    format = from_content_magic(bytes, path);
    if (format == AnyScanFormat::automatic)
      format = from_folder(path).value_or(AnyScanFormat::automatic);
    if (format == AnyScanFormat::automatic) format = from_size(png_size_of(bytes, path.string()));
  }

  AnyScanFile out;
  out.format = format;
  if (format == AnyScanFormat::npy) {
    out.scan = decode_npy_scan(bytes, path.string(), options.resolution_m.value_or(kNpyDefaultResolution));
    out.preset = "npy";
  } else if (format == AnyScanFormat::boreas) {
    out.scan = std::move(read_boreas(bytes, path, options.resolution_m, out.preset).scan);
  } else {
    DatasetPreset preset = format == AnyScanFormat::oxford   ? oxford_preset()
                           : format == AnyScanFormat::mulran ? mulran_preset()
                                                             : radiate_preset();
    if (options.resolution_m) preset.resolution_m = *options.resolution_m;
    std::int64_t stamp_us = 0;
    if (format == AnyScanFormat::mulran)
      if (const auto ns = numeric_stem(path)) stamp_us = stamp_to_us(*ns, StampUnit::nanoseconds);
    out.scan = std::move(decode_dataset_png(bytes, path.string(), preset, stamp_us).scan);
    out.preset = preset.name;
  }
  check_bins(path, out.scan, options.expected_bins);
  return out;
}

}  // namespace bfar::io
