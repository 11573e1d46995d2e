// Internal to io/: what the PNG readers check before decoding: the file's
// signature (and its big-endian fields), and the bound both decoders put on the image size a header may
// claim before its pixels are allocated.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::io {

/// The first 8 bytes of every PNG file.
inline constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

/// A big-endian 32-bit field of a PNG (chunk lengths, IHDR, gAMA).
inline std::uint32_t load_be32(const std::uint8_t* bytes) noexcept {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) |
         (std::uint32_t{bytes[2]} << 8) | std::uint32_t{bytes[3]};
}

/// Throws IoError(path, "file is empty" or "not a PNG file (no PNG
/// signature)") unless `bytes` starts with the signature: libpng's message
/// for a non-PNG file is cryptic, and an empty file deserves its own.
inline void check_png_signature(std::span<const std::uint8_t> bytes, const std::string& path) {
  if (bytes.empty()) throw IoError(path, "file is empty");
  if (bytes.size() < kPngSignature.size() ||
      std::memcmp(bytes.data(), kPngSignature.data(), kPngSignature.size()) != 0)
    throw IoError(path, "not a PNG file (no PNG signature)");
}

/// Deflate expands at most 1032:1 (RFC 1951: a 258-byte match per 2 bits),
/// so a PNG of `file_bytes` bytes cannot hold more than 1032 x file_bytes
/// bytes of rows (each row is one filter byte and `width` samples). A header
/// claiming more is corrupt or truncated: refuse it before allocating (a
/// 41-byte file had the decoders allocate 2 GiB; found by the PNG fuzz
/// targets, inputs in fuzz/regressions/).
inline void check_fits_in_file(std::size_t width, std::size_t height, std::size_t file_bytes,
                               const std::string& path) {
  constexpr std::uint64_t kMaxDeflateRatio = 1032;
  const std::uint64_t raw = (static_cast<std::uint64_t>(width) + 1) * height;
  if (raw > kMaxDeflateRatio * file_bytes)
    throw IoError(path, "is " + std::to_string(width) + " x " + std::to_string(height) +
                            " pixels, more than its " + std::to_string(file_bytes) +
                            " bytes can hold (truncated or corrupt)");
}

}  // namespace bfar::io
