#include "bfar/io/scan_file.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_limits.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::uint8_t, 6> kNpyMagic = {0x93, 'N', 'U', 'M', 'P', 'Y'};

template <std::size_t N>
bool starts_with(std::span<const std::uint8_t> bytes, const std::array<std::uint8_t, N>& magic) {
  return bytes.size() >= N && std::memcmp(bytes.data(), magic.data(), N) == 0;
}

// The content decides, never the extension: datasets and users rename files.
ScanFormat detect_format(std::span<const std::uint8_t> head, const std::string& name) {
  if (head.empty()) throw IoError(name, "file is empty");
  if (starts_with(head, kPngSignature)) return ScanFormat::oxford;
  if (starts_with(head, kNpyMagic)) return ScanFormat::npy;
  throw IoError(name, "unknown scan format (expected an Oxford radar PNG or a .npy file)");
}

void check_bins(const std::string& name, const AnyScan& scan, std::size_t expected) {
  const std::size_t bins = std::visit([](const auto& s) { return s.bins; }, scan);
  if (bins != expected)
    throw IoError(name,
                  "has " + std::to_string(bins) + " bins, expected " + std::to_string(expected));
}

}  // namespace

ScanFormat parse_scan_format(std::string_view text) {
  if (text == "auto") return ScanFormat::automatic;
  if (text == "oxford") return ScanFormat::oxford;
  if (text == "npy") return ScanFormat::npy;
  throw ConfigError("format", std::string(text), "expected one of auto, oxford, npy");
}

const char* to_string(ScanFormat format) noexcept {
  switch (format) {
    case ScanFormat::automatic:
      return "auto";
    case ScanFormat::oxford:
      return "oxford";
    case ScanFormat::npy:
      return "npy";
  }
  return "unknown";
}

AnyScan read_scan(const fs::path& path, const ScanReadOptions& options) {
  return decode_scan(read_file_bytes(path), path.string(), options);
}

AnyScan decode_scan(std::span<const std::uint8_t> bytes, const std::string& name,
                    const ScanReadOptions& options) {
  const ScanFormat format =
      options.format == ScanFormat::automatic ? detect_format(bytes, name) : options.format;
  if (format == ScanFormat::oxford) {
    OxfordReadOptions oxford;
    oxford.expected_bins = options.expected_bins;
    oxford.resolution_m = options.resolution_m;
    return decode_oxford_png(bytes, name, oxford);
  }
  AnyScan scan = decode_npy_scan(bytes, name, options.resolution_m);
  if (options.expected_bins) check_bins(name, scan, *options.expected_bins);
  return scan;
}

}  // namespace bfar::io
