#include "bfar/io/png_decoder.hpp"

#include <cstring>

#include "bfar/core/error.hpp"
#include "bfar/io/png_limits.hpp"

namespace bfar::io {
namespace {

// Each chunk: 4-byte big-endian length, 4-byte type, the data, 4-byte CRC.
constexpr std::size_t kChunkFraming = 12;
constexpr std::size_t kIhdrLength = 13;
// gAMA stores gamma * 100000; libpng 1.6 leaves 8-bit samples alone only
// within about 5 % of sRGB's 45455 (measured); 2 % keeps a margin.
constexpr std::uint32_t kSrgbGamma = 45455;
constexpr std::uint32_t kGammaTolerance = kSrgbGamma / 50;

[[noreturn]] void fail_corrupt(const std::string& path, const std::string& problem) {
  throw IoError(path, "cannot decode PNG (truncated or corrupt): " + problem);
}

// A chunk type as text: its four letters, or their hex codes if any is not one.
std::string type_text(const std::uint8_t* type) {
  bool letters = true;
  for (int i = 0; i < 4; ++i)
    letters = letters && ((type[i] >= 'A' && type[i] <= 'Z') || (type[i] >= 'a' && type[i] <= 'z'));
  if (letters) return std::string(reinterpret_cast<const char*>(type), 4);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "0x";
  for (int i = 0; i < 4; ++i) {
    out += kHex[type[i] >> 4];
    out += kHex[type[i] & 0xF];
  }
  return out;
}

}  // namespace

PngChunkFacts inspect_png_chunks(std::span<const std::uint8_t> bytes, const std::string& path) {
  check_png_signature(bytes, path);

  PngChunkFacts facts;
  bool seen_ihdr = false;
  bool before_image_data = true;
  for (std::size_t pos = kPngSignature.size(); pos < bytes.size();) {
    const std::size_t left = bytes.size() - pos;
    if (left < kChunkFraming)
      fail_corrupt(path, "the file ends " + std::to_string(left) + " bytes into the chunk at byte " +
                             std::to_string(pos));
    const std::uint32_t length = load_be32(bytes.data() + pos);
    const std::uint8_t* type = bytes.data() + pos + 4;
    const std::uint8_t* data = type + 4;
    if (length > left - kChunkFraming)
      fail_corrupt(path, "chunk " + type_text(type) + " at byte " + std::to_string(pos) +
                             " declares " + std::to_string(length) + " bytes, more than the " +
                             std::to_string(left - kChunkFraming) + " left in the file");
    const bool ihdr = std::memcmp(type, "IHDR", 4) == 0;
    if ((pos == kPngSignature.size()) != ihdr)
      fail_corrupt(path, ihdr ? "IHDR is not the first chunk" : "no IHDR chunk");
    if (ihdr) {
      if (length != kIhdrLength)
        fail_corrupt(path, "IHDR has " + std::to_string(length) + " bytes, not 13");
      facts.width = load_be32(data);
      facts.height = load_be32(data + 4);
      facts.bit_depth = data[8];
      facts.colour_type = data[9];
      seen_ihdr = true;
    } else if (std::memcmp(type, "IEND", 4) == 0) {
      break;
    } else if (std::memcmp(type, "IDAT", 4) == 0) {
      before_image_data = false;
    } else if (before_image_data && length == 4 && std::memcmp(type, "gAMA", 4) == 0) {
      facts.gamma = load_be32(data);
    }
    pos += kChunkFraming + length;
  }
  if (!seen_ihdr) fail_corrupt(path, "no IHDR chunk");
  return facts;
}

void check_gamma_keeps_bytes(const PngChunkFacts& facts, const std::string& path) {
  if (facts.gamma && (*facts.gamma + kGammaTolerance < kSrgbGamma ||
                      *facts.gamma > kSrgbGamma + kGammaTolerance))
    throw IoError(path, "has gAMA " + number_text(*facts.gamma / 100000.0) +
                            ": only PNGs without gAMA or with sRGB's 0.45455 are read, as libpng "
                            "gamma-corrects other gammas and the radar bytes must stay unchanged");
}

PngDecoder::PngDecoder(std::span<const std::uint8_t> bytes, const std::string& path) : path_(path) {
  image_.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_memory(&image_, bytes.data(), bytes.size()) == 0) fail_decoding();
}

PngDecoder::~PngDecoder() { png_image_free(&image_); }

std::vector<std::uint8_t> PngDecoder::read_gray8() {
  image_.format = PNG_FORMAT_GRAY;
  // Not PNG_IMAGE_SIZE, whose arithmetic is 32-bit.
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(image_.width) * image_.height);
  if (png_image_finish_read(&image_, nullptr, pixels.data(), 0, nullptr) == 0) fail_decoding();
  return pixels;
}

void PngDecoder::fail_decoding() const { fail_corrupt(path_, image_.message); }

}  // namespace bfar::io
