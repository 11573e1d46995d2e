// Internal to io/: what both PNG scan readers (oxford_png.cpp, png_gray.cpp)
// do around libpng's simplified read API: the checks on the file's chunks
// before libpng sees it, and the png_image they decode through.
//
// The simplified API is used for its exception-free error reporting, but it
// offers no control over ancillary chunks, and it allocates a chunk's
// declared length before reading the chunk: a 393-byte file declaring a
// 1.9 GB zTXt had it allocate 1.9 GB (fuzz_dataset_scan, input in
// fuzz/regressions/). So every chunk's length is checked against the bytes the
// file has before libpng reads any of it.
#pragma once

#include <png.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace bfar::io {

/// What the readers need from the file's chunks that the simplified API
/// hides: the IHDR fields and a gAMA chunk before the image data.
struct PngChunkFacts {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bit_depth = 0;
  int colour_type = 0;                  ///< 0 grayscale, 2 RGB, 3 palette, 4 gray + alpha, 6 RGBA
  std::optional<std::uint32_t> gamma;  ///< gAMA's value (gamma x 100000), if before IDAT
};

/// Checks the signature and walks the chunks up to IEND: IHDR first, and no
/// chunk declaring more bytes than the file has left. Throws IoError(path,
/// problem): "file is empty", "not a PNG file (no PNG signature)", or
/// "cannot decode PNG (truncated or corrupt): ..." naming the chunk and byte.
PngChunkFacts inspect_png_chunks(std::span<const std::uint8_t> bytes, const std::string& path);

/// Throws IoError(path, ...) for a gAMA chunk more than 2 % away from sRGB's
/// 0.45455: libpng's simplified API would gamma-correct the samples, and radar
/// bytes must come back as stored.
void check_gamma_keeps_bytes(const PngChunkFacts& facts, const std::string& path);

/// libpng's png_image between begin_read and finish_read, reading from memory
/// that must outlive it. png_image_free is a no-op once libpng has released
/// the image itself (after finish_read or an error).
class PngDecoder {
 public:
  /// Reads the header through libpng; throws IoError(path, "cannot decode
  /// PNG (truncated or corrupt): " + libpng's message).
  PngDecoder(std::span<const std::uint8_t> bytes, const std::string& path);
  ~PngDecoder();
  PngDecoder(const PngDecoder&) = delete;
  PngDecoder& operator=(const PngDecoder&) = delete;

  const png_image& image() const noexcept { return image_; }

  /// Decodes into 8-bit gray, one byte per pixel, rows packed; same errors.
  std::vector<std::uint8_t> read_gray8();

 private:
  [[noreturn]] void fail_decoding() const;

  png_image image_{};
  const std::string& path_;
};

}  // namespace bfar::io
