#include "bfar/io/png_gray.hpp"

#include <png.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>
#include <span>
#include <string>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/png_encode.hpp"
#include "bfar/io/png_limits.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::uint8_t, 8> kSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
// Signature (8), IHDR length + type (8), width (4), height (4), bit depth (1), colour type (1).
constexpr std::size_t kIhdrEnd = 26;
// The chunks before IDAT fit in this in any ordinary file.
constexpr std::size_t kHeadBytes = std::size_t{64} * 1024;
// A MulRan image is 400 x 3360 bytes; refuse corrupt headers asking for
// more than a thousand times that before allocating.
constexpr std::uint64_t kMaxPixels = std::uint64_t{1} << 31;
// gAMA stores gamma * 100000; libpng leaves 8-bit samples alone within about
// 5 % of sRGB's 45455 (measured in oxford_png.cpp); 2 % keeps a margin.
constexpr std::uint32_t kSrgbGamma = 45455;
constexpr std::uint32_t kGammaTolerance = kSrgbGamma / 50;
constexpr int kColourGray = 0;

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw IoError(name, problem);
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// The signature and IHDR checks of both readers, on the file's first bytes.
void check_head(std::span<const std::uint8_t> head, const std::string& path) {
  if (head.empty()) fail(path, "file is empty");
  if (head.size() < kSignature.size() ||
      std::memcmp(head.data(), kSignature.data(), kSignature.size()) != 0)
    fail(path, "not a PNG file (no PNG signature)");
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

// The gAMA value among the chunks before IDAT, if any.
std::optional<std::uint32_t> find_gamma(std::span<const std::uint8_t> head) {
  std::size_t pos = kSignature.size();
  while (pos + 8 <= head.size()) {
    const std::size_t length = be32(head.data() + pos);
    const std::uint8_t* type = head.data() + pos + 4;
    if (std::memcmp(type, "IDAT", 4) == 0 || std::memcmp(type, "IEND", 4) == 0) break;
    if (std::memcmp(type, "gAMA", 4) == 0 && length == 4 && pos + 12 <= head.size())
      return be32(head.data() + pos + 8);
    pos += 12 + length;
  }
  return std::nullopt;
}

// png_image between begin_read and finish_read; png_image_free is a no-op once
// libpng has released it itself.
class Decoder {
 public:
  Decoder(std::span<const std::uint8_t> bytes, const std::string& path) : path_(path) {
    image_.version = PNG_IMAGE_VERSION;
    if (png_image_begin_read_from_memory(&image_, bytes.data(), bytes.size()) == 0)
      fail_decoding();
  }
  ~Decoder() { png_image_free(&image_); }
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;

  const png_image& image() const noexcept { return image_; }

  void finish(std::uint8_t* pixels) {
    image_.format = PNG_FORMAT_GRAY;
    if (png_image_finish_read(&image_, nullptr, pixels, 0, nullptr) == 0) fail_decoding();
  }

 private:
  [[noreturn]] void fail_decoding() const {
    fail(path_, std::string("cannot decode PNG (truncated or corrupt): ") + image_.message);
  }
  png_image image_{};
  const std::string& path_;
};

}  // namespace

PngSize read_png_size(const fs::path& path) {
  return png_size_of(read_file_bytes(path, kIhdrEnd), path.string());
}

PngSize png_size_of(std::span<const std::uint8_t> head, const std::string& name) {
  check_head(head, name);
  return {be32(head.data() + 16), be32(head.data() + 20)};
}

GrayImage read_gray_png(const fs::path& path) {
  return decode_gray_png(read_file_bytes(path), path.string());
}

GrayImage decode_gray_png(std::span<const std::uint8_t> bytes, const std::string& path) {
  check_head(bytes, path);
  const std::span<const std::uint8_t> head = bytes.first(std::min(bytes.size(), kHeadBytes));
  const int bit_depth = head[24];
  const int colour_type = head[25];
  if (colour_type != kColourGray || bit_depth != 8)
    fail(path, "is " + std::to_string(bit_depth) + "-bit " + colour_name(colour_type) +
                   ", expected 8-bit grayscale (a radar scan)");
  if (const auto gamma = find_gamma(head);
      gamma && (*gamma + kGammaTolerance < kSrgbGamma || *gamma > kSrgbGamma + kGammaTolerance))
    fail(path, "has gAMA " + number_text(*gamma / 100000.0) +
                   ": only PNGs without gAMA or with sRGB's 0.45455 are read, as libpng "
                   "gamma-corrects other gammas and the radar bytes must stay unchanged");

  Decoder decoder(bytes, path);
  GrayImage out;
  out.width = decoder.image().width;
  out.height = decoder.image().height;
  if (out.width == 0 || out.height == 0 ||
      static_cast<std::uint64_t>(out.width) * out.height > kMaxPixels)
    fail(path, "is " + std::to_string(out.width) + " x " + std::to_string(out.height) +
                   " pixels: not a plausible radar scan");
  check_fits_in_file(out.width, out.height, bytes.size(), path);
  out.pixels.resize(out.width * out.height);
  decoder.finish(out.pixels.data());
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
