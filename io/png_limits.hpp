// Internal to io/: the bound both PNG decoders put on the image size a
// header may claim before its pixels are allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::io {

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
