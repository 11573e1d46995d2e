// Tests of the Oxford radar PNG reader and writer: the row layout both ways
// (checked against libpng directly, not only through our own pair), and each
// bad file giving an IoError that names the file and the problem.
#include "bfar/io/oxford_png.hpp"

#include "bfar/io/png_gray.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/core/error.hpp"
#include "io_test_support.hpp"
#include "../test_units.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;
using bfar::test::kPi;

class OxfordPngTest : public test::ScratchDirTest {};

using test::entries;
using test::expect_io_error;
using test::read_raw;
using test::write_raw;

// Writes pixels of any simplified-API format, as a third party would.
void write_png(const fs::path& path, std::uint32_t width, std::uint32_t height,
               std::uint32_t format, const void* pixels) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = width;
  image.height = height;
  image.format = format;
  ASSERT_NE(png_image_write_to_file(&image, path.c_str(), 0, pixels, 0, nullptr), 0)
      << image.message;
}

// Decodes an 8-bit gray PNG with libpng alone.
std::vector<std::uint8_t> read_gray_png(const fs::path& path, std::uint32_t& width,
                                        std::uint32_t& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  EXPECT_NE(png_image_begin_read_from_file(&image, path.c_str()), 0) << image.message;
  image.format = PNG_FORMAT_GRAY;
  width = image.width;
  height = image.height;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height);
  EXPECT_NE(png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr), 0)
      << image.message;
  return pixels;
}

// --- A minimal PNG encoder, for files libpng's simplified writer cannot make
// (sub-8-bit depths, a gAMA chunk): zlib "stored" blocks need no compressor.

std::uint32_t crc32(std::string_view bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char c : bytes) {
    crc ^= static_cast<unsigned char>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string be32(std::uint32_t value) {
  std::string out(4, '\0');
  for (std::size_t i = 0; i < 4; ++i) out[i] = static_cast<char>(value >> (24 - 8 * i));
  return out;
}

std::string chunk(std::string_view type, std::string_view data) {
  const std::string body = std::string(type) + std::string(data);
  return be32(static_cast<std::uint32_t>(data.size())) + body + be32(crc32(body));
}

std::string zlib_stored(std::string_view raw) {
  std::string out = "\x78\x01";
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(raw.size() - pos, 65535);
    const bool last = pos + n == raw.size();
    out += static_cast<char>(last ? 1 : 0);
    out += static_cast<char>(n & 0xFF);
    out += static_cast<char>(n >> 8);
    out += static_cast<char>(~n & 0xFF);
    out += static_cast<char>((~n >> 8) & 0xFF);
    out += raw.substr(pos, n);
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1, b = 0;
  for (const char c : raw) {
    a = (a + static_cast<unsigned char>(c)) % 65521;
    b = (b + a) % 65521;
  }
  return out + be32((b << 16) | a);
}

// A grayscale PNG of `rows` (each already packed at `bit_depth`), with
// `extra` chunks between IHDR and IDAT.
std::string gray_png(std::uint32_t width, const std::vector<std::string>& rows, int bit_depth,
                     const std::string& extra = "") {
  std::string ihdr = be32(width) + be32(static_cast<std::uint32_t>(rows.size()));
  ihdr += static_cast<char>(bit_depth);
  ihdr += std::string("\0\0\0\0", 4);  // gray, deflate, no filter method, no interlace
  std::string raw;
  for (const auto& row : rows) raw += '\0' + row;  // filter type None
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + extra +
         chunk("IDAT", zlib_stored(raw)) + chunk("IEND", "");
}

// A scan with every kind of metadata worth round-tripping.
ScanU8 sample_scan(std::size_t azimuths, std::size_t bins) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  std::uint32_t state = 12345;
  for (auto& v : scan.data) {
    state = state * 1664525u + 1013904223u;
    v = static_cast<std::uint8_t>(state >> 24);
  }
  for (std::size_t a = 0; a < azimuths; ++a) {
    scan.timestamps_us[a] = 1547131046353776 + 625 * static_cast<std::int64_t>(a);
    scan.angles_rad[a] = evenly_spaced_angle(a, azimuths) + 1e-4 * static_cast<double>(a % 3);
    scan.valid[a] = a % 5 == 3 ? 0 : 1;
  }
  scan.timestamps_us[0] = -5;  // sign survives the int64 bytes
  return scan;
}

double angle_error(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * kPi);
  return std::abs(d);
}

TEST_F(OxfordPngTest, RoundTripKeepsMetadataAndBins) {
  const ScanU8 scan = sample_scan(37, 53);
  const fs::path path = file("scan.png");
  write_oxford_png(path, scan);

  OxfordReadOptions options;
  options.resolution_m = 0.0596;
  options.range_offset_m = 0.25;
  const ScanU8 read = read_oxford_png(path, options);
  EXPECT_EQ(read.azimuths, 37u);
  EXPECT_EQ(read.bins, 53u);
  EXPECT_EQ(read.data, scan.data);
  EXPECT_EQ(read.timestamps_us, scan.timestamps_us);
  EXPECT_EQ(read.valid, scan.valid);
  ASSERT_EQ(read.angles_rad.size(), 37u);
  for (std::size_t a = 0; a < 37; ++a)
    EXPECT_LE(angle_error(read.angles_rad[a], scan.angles_rad[a]), kPi / 5600 + 1e-12) << a;
  EXPECT_DOUBLE_EQ(read.resolution_m, 0.0596);
  EXPECT_DOUBLE_EQ(read.range_offset_m, 0.25);
}

TEST_F(OxfordPngTest, WritesTheOxfordRowLayout) {
  ScanU8 scan = ScanU8::zeros(3, 2);
  scan.timestamps_us = {0x0102030405060708, -2, 0};
  scan.angles_rad = {2.0 * kPi * 1234 / 5600, -kPi / 2, 5.0 * kPi};
  scan.valid = {1, 0, 1};
  scan.data = {10, 11, 20, 21, 30, 31};
  write_oxford_png(file("layout.png"), scan);

  std::uint32_t width = 0, height = 0;
  const auto pixels = read_gray_png(file("layout.png"), width, height);
  ASSERT_EQ(width, 13u);
  ASSERT_EQ(height, 3u);
  const auto row = [&](std::size_t a) { return pixels.data() + a * width; };
  EXPECT_EQ(std::vector<std::uint8_t>(row(0), row(0) + 8),
            (std::vector<std::uint8_t>{8, 7, 6, 5, 4, 3, 2, 1}));
  EXPECT_EQ(std::vector<std::uint8_t>(row(1), row(1) + 8),
            (std::vector<std::uint8_t>{0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  const auto encoder = [&](std::size_t a) { return row(a)[8] | (row(a)[9] << 8); };
  EXPECT_EQ(encoder(0), 1234);
  EXPECT_EQ(encoder(1), 4200);  // -pi/2 is three quarters of a turn
  EXPECT_EQ(encoder(2), 2800);  // 5 pi is half a turn
  EXPECT_EQ(row(0)[10], 255);
  EXPECT_EQ(row(1)[10], 0);
  EXPECT_EQ(row(2)[10], 255);
  EXPECT_EQ(row(2)[11], 30);
  EXPECT_EQ(row(2)[12], 31);
}

TEST_F(OxfordPngTest, EncoderRoundsToTheNearestCountAndWraps) {
  ScanU8 scan = ScanU8::zeros(4, 1);
  const double step = 2.0 * kPi / 5600;
  scan.angles_rad = {2.0 * kPi - 1e-9, 10.4 * step, 10.6 * step, -1e-9};
  write_oxford_png(file("wrap.png"), scan);
  const ScanU8 read = read_oxford_png(file("wrap.png"));
  EXPECT_EQ(read.angles_rad[0], 0.0);
  EXPECT_DOUBLE_EQ(read.angles_rad[1], 10.0 / 5600 * 2.0 * kPi);
  EXPECT_DOUBLE_EQ(read.angles_rad[2], 11.0 / 5600 * 2.0 * kPi);
  EXPECT_EQ(read.angles_rad[3], 0.0);
}

TEST_F(OxfordPngTest, ReadsARowLayoutWrittenByAnotherTool) {
  constexpr std::uint32_t width = 11 + 4;
  std::vector<std::uint8_t> pixels(2 * width, 0);
  // Row 0: timestamp 1000000 us, encoder 2800 (pi), measured, bins 1 2 3 4.
  const std::array<std::uint8_t, 15> row0 = {0x40, 0x42, 0x0F, 0, 0, 0, 0, 0, 0xF0, 0x0A, 255,
                                             1,    2,    3,    4};
  // Row 1: timestamp 1000250, encoder 5599, flag 254 (not measured).
  const std::array<std::uint8_t, 15> row1 = {0x3A, 0x43, 0x0F, 0, 0, 0, 0, 0, 0xDF, 0x15, 254,
                                             9,    8,    7,    6};
  std::copy(row0.begin(), row0.end(), pixels.begin());
  std::copy(row1.begin(), row1.end(), pixels.begin() + width);
  write_png(file("other.png"), width, 2, PNG_FORMAT_GRAY, pixels.data());

  const ScanU8 scan = read_oxford_png(file("other.png"));
  EXPECT_EQ(scan.bins, 4u);
  EXPECT_EQ(scan.timestamps_us, (std::vector<std::int64_t>{1000000, 1000250}));
  EXPECT_DOUBLE_EQ(scan.angles_rad[0], kPi);
  EXPECT_DOUBLE_EQ(scan.angles_rad[1], 5599.0 / 5600 * 2.0 * kPi);
  EXPECT_EQ(scan.valid, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(scan.data, (std::vector<std::uint8_t>{1, 2, 3, 4, 9, 8, 7, 6}));
}

TEST_F(OxfordPngTest, ChecksExpectedBinsAndAzimuths) {
  write_oxford_png(file("scan.png"), sample_scan(37, 53));
  OxfordReadOptions options;
  options.expected_bins = 3768;
  expect_io_error([&] { read_oxford_png(file("scan.png"), options); }, file("scan.png"),
                  {"has 53 bins, expected 3768"});
  options.expected_bins = 53;
  options.expected_azimuths = 400;
  expect_io_error([&] { read_oxford_png(file("scan.png"), options); }, file("scan.png"),
                  {"has 37 azimuths, expected 400"});
  options.expected_azimuths = 37;
  EXPECT_EQ(read_oxford_png(file("scan.png"), options).bins, 53u);
}

TEST_F(OxfordPngTest, RejectsATruncatedPng) {
  write_oxford_png(file("full.png"), sample_scan(64, 500));  // random bins: barely compressible
  const std::string full = read_raw(file("full.png"));
  ASSERT_GT(full.size(), 10000u);
  write_raw(file("half.png"), full.substr(0, full.size() / 2));
  expect_io_error([&] { read_oxford_png(file("half.png")); }, file("half.png"),
                  {"cannot decode PNG (truncated or corrupt)"});
}

// libpng allocates a chunk's declared length before reading the chunk: 393
// bytes declaring a 1.9 GB zTXt had it allocate 1.9 GB (fuzz_dataset_scan).
// Both PNG readers refuse such a file, naming the chunk, before libpng runs.
TEST_F(OxfordPngTest, BothPngReadersRefuseAChunkLongerThanTheFile) {
  const std::vector<std::string> rows(2, std::string(20, '\x40'));
  const std::string good = gray_png(20, rows, 8);
  constexpr std::size_t kAfterIhdr = 8 + 25;  // the signature, then IHDR's 13 bytes framed
  const std::string bomb =
      good.substr(0, kAfterIhdr) + be32(0x71779898) + "zTXt" + good.substr(kAfterIhdr);
  write_raw(file("bomb.png"), bomb);
  const std::string left = "more than the " + std::to_string(bomb.size() - kAfterIhdr - 12) +
                           " left in the file";
  expect_io_error([&] { read_oxford_png(file("bomb.png")); }, file("bomb.png"),
                  {"truncated or corrupt", "chunk zTXt at byte 33 declares 1903663256 bytes", left});
  const std::vector<std::uint8_t> bytes(bomb.begin(), bomb.end());
  expect_io_error([&] { decode_gray_png(bytes, "bomb.png"); }, "bomb.png",
                  {"truncated or corrupt", "chunk zTXt at byte 33 declares 1903663256 bytes", left});

  // A type that is not four letters is shown by its codes; IHDR must come first.
  const std::string odd = good.substr(0, kAfterIhdr) + be32(1000) + std::string("\x01\xff" "AB", 4) +
                          good.substr(kAfterIhdr);
  write_raw(file("odd.png"), odd);
  expect_io_error([&] { read_oxford_png(file("odd.png")); }, file("odd.png"),
                  {"chunk 0x01ff4142 at byte 33 declares 1000 bytes"});
  const std::string late = good.substr(0, 8) + chunk("tEXt", "a\0b") + good.substr(8);
  write_raw(file("late.png"), late);
  expect_io_error([&] { read_oxford_png(file("late.png")); }, file("late.png"), {"no IHDR chunk"});
  const std::string cut = good.substr(0, good.size() - 5);  // inside IEND's 12 bytes
  write_raw(file("cut.png"), cut);
  expect_io_error([&] { read_oxford_png(file("cut.png")); }, file("cut.png"),
                  {"the file ends 7 bytes into the chunk at byte"});
}

TEST_F(OxfordPngTest, RejectsCorruptImageData) {
  write_oxford_png(file("full.png"), sample_scan(64, 500));
  std::string bytes = read_raw(file("full.png"));
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] ^= 0x5A;
  write_raw(file("corrupt.png"), bytes);
  expect_io_error([&] { read_oxford_png(file("corrupt.png")); }, file("corrupt.png"),
                  {"cannot decode PNG"});
}

TEST_F(OxfordPngTest, RejectsMissingEmptyAndNonPngFiles) {
  expect_io_error([&] { read_oxford_png(file("missing.png")); }, file("missing.png"),
                  {"file does not exist"});
  write_raw(file("empty.png"), "");
  expect_io_error([&] { read_oxford_png(file("empty.png")); }, file("empty.png"),
                  {"file is empty"});
  write_raw(file("text.png"), "timestamp,x,y\n1,2,3\n");
  expect_io_error([&] { read_oxford_png(file("text.png")); }, file("text.png"),
                  {"not a PNG file"});
  write_raw(file("short.png"), "\x89PN");
  expect_io_error([&] { read_oxford_png(file("short.png")); }, file("short.png"),
                  {"not a PNG file"});
  write_raw(file("signature-only.png"), std::string("\x89PNG\r\n\x1a\n", 8));
  expect_io_error([&] { read_oxford_png(file("signature-only.png")); },
                  file("signature-only.png"), {"cannot decode PNG"});
}

TEST_F(OxfordPngTest, RejectsColourAndAlphaPngsSayingWhatTheyAre) {
  const std::vector<std::uint8_t> rgb(3 * 20 * 4, 100);
  write_png(file("rgb.png"), 20, 4, PNG_FORMAT_RGB, rgb.data());
  expect_io_error([&] { read_oxford_png(file("rgb.png")); }, file("rgb.png"),
                  {"is 8-bit RGB", "expected 8-bit grayscale"});
  write_png(file("rgba.png"), 15, 4, PNG_FORMAT_RGBA, rgb.data());
  expect_io_error([&] { read_oxford_png(file("rgba.png")); }, file("rgba.png"), {"RGBA"});
  write_png(file("ga.png"), 20, 4, PNG_FORMAT_GA, rgb.data());
  expect_io_error([&] { read_oxford_png(file("ga.png")); }, file("ga.png"),
                  {"grayscale with alpha"});
}

TEST_F(OxfordPngTest, RejectsOtherBitDepths) {
  const std::vector<std::uint16_t> wide(20 * 4, 1000);
  write_png(file("16bit.png"), 20, 4, PNG_FORMAT_LINEAR_Y, wide.data());
  expect_io_error([&] { read_oxford_png(file("16bit.png")); }, file("16bit.png"),
                  {"is 16-bit grayscale", "expected 8-bit grayscale"});
  // 4-bit: the simplified API would quietly expand 0..15 to 0..255.
  const std::vector<std::string> rows(2, std::string(10, '\x12'));
  write_raw(file("4bit.png"), gray_png(20, rows, 4));
  expect_io_error([&] { read_oxford_png(file("4bit.png")); }, file("4bit.png"),
                  {"is 4-bit grayscale"});
}

TEST_F(OxfordPngTest, RejectsAGammaThatLibpngWouldApply) {
  const std::vector<std::string> rows(2, std::string(20, '\x40'));
  write_raw(file("linear.png"), gray_png(20, rows, 8, chunk("gAMA", be32(100000))));
  expect_io_error([&] { read_oxford_png(file("linear.png")); }, file("linear.png"),
                  {"has gAMA 1", "unchanged"});
  // No gamma, or sRGB's, leaves the bytes as stored.
  write_raw(file("plain.png"), gray_png(20, rows, 8));
  EXPECT_EQ(read_oxford_png(file("plain.png")).data, std::vector<std::uint8_t>(18, 0x40));
  write_raw(file("srgb.png"), gray_png(20, rows, 8, chunk("gAMA", be32(45455))));
  EXPECT_EQ(read_oxford_png(file("srgb.png")).data, std::vector<std::uint8_t>(18, 0x40));
}

TEST_F(OxfordPngTest, RejectsPngsTooNarrowForTheMetadata) {
  const std::vector<std::uint8_t> pixels(11 * 3, 0);
  write_png(file("narrow.png"), 11, 3, PNG_FORMAT_GRAY, pixels.data());
  expect_io_error([&] { read_oxford_png(file("narrow.png")); }, file("narrow.png"),
                  {"is 11 pixels wide", "too narrow for the 11 metadata columns"});
  write_png(file("tiny.png"), 3, 3, PNG_FORMAT_GRAY, pixels.data());
  expect_io_error([&] { read_oxford_png(file("tiny.png")); }, file("tiny.png"),
                  {"too narrow"});
}

TEST_F(OxfordPngTest, RejectsInvalidOptions) {
  write_oxford_png(file("scan.png"), sample_scan(2, 2));
  OxfordReadOptions options;
  options.resolution_m = 0.0;
  EXPECT_THROW(read_oxford_png(file("scan.png"), options), ConfigError);
  options.resolution_m = 0.0438;
  options.range_offset_m = std::nan("");
  EXPECT_THROW(read_oxford_png(file("scan.png"), options), ConfigError);
}

TEST_F(OxfordPngTest, WriterUsesDefaultsForEmptyMetadata) {
  ScanU8 scan;
  scan.azimuths = 4;
  scan.bins = 3;
  scan.data.assign(12, 5);
  write_oxford_png(file("bare.png"), scan);
  const ScanU8 read = read_oxford_png(file("bare.png"));
  EXPECT_EQ(read.timestamps_us, (std::vector<std::int64_t>(4, 0)));
  EXPECT_EQ(read.valid, (std::vector<std::uint8_t>(4, 1)));
  for (std::size_t a = 0; a < 4; ++a)
    EXPECT_DOUBLE_EQ(read.angles_rad[a], evenly_spaced_angle(a, 4));
}

TEST_F(OxfordPngTest, WriterRejectsInconsistentScans) {
  ScanU8 scan = ScanU8::zeros(4, 3);
  scan.data.pop_back();
  EXPECT_THROW(write_oxford_png(file("a.png"), scan), InputError);
  scan = ScanU8::zeros(4, 3);
  scan.valid.resize(3);
  EXPECT_THROW(write_oxford_png(file("b.png"), scan), InputError);
  scan = ScanU8::zeros(4, 3);
  scan.angles_rad[2] = std::nan("");
  EXPECT_THROW(write_oxford_png(file("c.png"), scan), InputError);
  EXPECT_THROW(write_oxford_png(file("d.png"), ScanU8::zeros(4, 0)), InputError);
  EXPECT_THROW(write_oxford_png(file("e.png"), ScanU8::zeros(0, 4)), InputError);
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(OxfordPngTest, WriterIsAtomic) {
  const fs::path target = dir_ / "missing-dir" / "scan.png";
  expect_io_error([&] { write_oxford_png(target, sample_scan(3, 3)); }, target,
                  {"cannot write PNG"});
  EXPECT_TRUE(entries(dir_).empty());

  write_raw(file("scan.png"), "previous content");
  const ScanU8 scan = sample_scan(5, 7);
  write_oxford_png(file("scan.png"), scan);
  EXPECT_EQ(read_oxford_png(file("scan.png")).data, scan.data);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"scan.png"});
}

}  // namespace
}  // namespace bfar::io
