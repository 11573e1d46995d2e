// Internal to io/: what the PNG readers check before decoding: the file's
// signature, and the bound both decoders put on the image size a header may
// claim before its pixels are allocated.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::io {

/// The first 8 bytes of every PNG file.
inline constexpr std::array<std::uint8_t, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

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
