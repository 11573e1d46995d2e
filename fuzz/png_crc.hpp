// Mutated PNGs would almost all stop at libpng's CRC check of their first
// changed chunk, so the decoders' own checks behind it (sizes, formats,
// gamma, the rows) would see few inputs. The PNG targets therefore recompute
// every chunk's CRC of an input that starts with the PNG signature before
// decoding it (zlib's crc32, what libpng checks against).
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

namespace bfar::fuzz {

inline std::vector<std::uint8_t> with_png_crcs(std::span<const std::uint8_t> bytes) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> out(bytes.begin(), bytes.end());
  if (out.size() < 8 || std::memcmp(out.data(), kSignature, 8) != 0) return out;
  std::size_t pos = 8;
  // Each chunk: 4-byte big-endian length, 4-byte type, data, 4-byte CRC of type + data.
  while (pos + 12 <= out.size()) {
    const std::uint32_t length = (std::uint32_t{out[pos]} << 24) | (std::uint32_t{out[pos + 1]} << 16) |
                                 (std::uint32_t{out[pos + 2]} << 8) | std::uint32_t{out[pos + 3]};
    if (length > out.size() - pos - 12) break;
    const auto crc = static_cast<std::uint32_t>(
        crc32(0L, out.data() + pos + 4, static_cast<uInt>(length + 4)));
    std::uint8_t* at = out.data() + pos + 8 + length;
    at[0] = static_cast<std::uint8_t>(crc >> 24);
    at[1] = static_cast<std::uint8_t>(crc >> 16);
    at[2] = static_cast<std::uint8_t>(crc >> 8);
    at[3] = static_cast<std::uint8_t>(crc);
    pos += 12 + length;
  }
  return out;
}

}  // namespace bfar::fuzz
