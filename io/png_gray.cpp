#include "bfar/io/png_gray.hpp"

#include <cstring>
#include <span>
#include <string>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/png_decoder.hpp"
#include "bfar/io/png_encode.hpp"
#include "bfar/io/png_limits.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

// Signature (8), IHDR length + type (8), width (4), height (4), bit depth (1), colour type (1).
constexpr std::size_t kIhdrEnd = 26;
// A MulRan image is 400 x 3360 bytes; refuse corrupt headers asking for
// more than a thousand times that before allocating.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 31;
constexpr int kColourGray = 0;

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw IoError(name, problem);
}

// The signature and IHDR checks on a file's first bytes, for its size alone
// (the decoder checks the whole chunk list: inspect_png_chunks).
void check_head(std::span<const std::uint8_t> head, const std::string& path) {
  check_png_signature(head, path);
  if (head.size() < kIhdrEnd || std::memcmp(head.data() + 12, "IHDR", 4) != 0)
    fail(path, "cannot decode PNG (truncated or corrupt): no IHDR chunk");
}

const char* colour_name(int colour_type) {
  switch (colour_type) {
    case 0:
      return "grayscale";
    case 2:
      return "RGB";
    case 3:
      return "palette-colour";
    case 4:
      return "grayscale with alpha";
    case 6:
      return "RGBA";
    default:
      return "unknown colour type";
  }
}

}  // namespace

PngSize read_png_size(const fs::path& path) {
  return png_size_of(read_file_bytes(path, kIhdrEnd), path.string());
}

PngSize png_size_of(std::span<const std::uint8_t> head, const std::string& name) {
  check_head(head, name);
  return {load_be32(head.data() + 16), load_be32(head.data() + 20)};
}

GrayImage read_gray_png(const fs::path& path) {
  return decode_gray_png(read_file_bytes(path), path.string());
}

GrayImage decode_gray_png(std::span<const std::uint8_t> bytes, const std::string& path) {
  const PngChunkFacts facts = inspect_png_chunks(bytes, path);
  if (facts.colour_type != kColourGray || facts.bit_depth != 8)
    fail(path, "is " + std::to_string(facts.bit_depth) + "-bit " + colour_name(facts.colour_type) +
                   ", expected 8-bit grayscale (a radar scan)");
  check_gamma_keeps_bytes(facts, path);

  PngDecoder decoder(bytes, path);
  GrayImage out;
  out.width = decoder.image().width;
  out.height = decoder.image().height;
  if (out.width == 0 || out.height == 0 ||
      static_cast<std::uint64_t>(out.width) * out.height > kMaxPixels)
    fail(path, "is " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                   " pixels: not a plausible radar scan");
  check_fits_in_file(out.width, out.height, bytes.size(), path);
  out.pixels = decoder.read_gray8();
  return out;
}

void write_gray_png(const fs::path& path, const GrayImage& image) {
  constexpr std::size_t kPngMax = 0x7FFFFFFF;
  if (image.width == 0 || image.height == 0 || image.width > kPngMax || image.height > kPngMax)
    throw InputError("write_gray_png: a " + std::to_string(image.width) + " x " +
                     std::to_string(image.height) + " image cannot be written as a PNG");
  if (image.pixels.size() != image.width * image.height)
    throw InputError("write_gray_png: " + std::to_string(image.pixels.size()) + " pixels for a " +
                     std::to_string(image.width) + " x " + std::to_string(image.height) + " image");
  write_atomically(path, [&](const fs::path& temp) {
    std::string error;
    if (!write_gray8_png(temp.c_str(), image.pixels.data(), image.width, image.height, error))
      throw IoError(temp.string(), error);
  });
}

}  // namespace bfar::io
