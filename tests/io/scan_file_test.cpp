// Tests of read_scan's format choice and of the atomic file primitives every
// io writer is built on.
#include "bfar/io/scan_file.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bfar/io/atomic_file.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/core/error.hpp"
#include "io_test_support.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

class IoFileTest : public test::ScratchDirTest {};

using ScanFileTest = IoFileTest;
using AtomicFileTest = IoFileTest;

using test::entries;
using test::expect_io_error;
using test::read_raw;
using test::write_raw;

ScanU8 small_scan() {
  ScanU8 scan = ScanU8::zeros(6, 4);
  for (std::size_t i = 0; i < scan.data.size(); ++i) scan.data[i] = static_cast<std::uint8_t>(i);
  for (std::size_t a = 0; a < 6; ++a) scan.timestamps_us[a] = 1000 + static_cast<std::int64_t>(a);
  return scan;
}

// --- format names

TEST(ScanFormatTest, ParsesEachNameAndPrintsItBack) {
  for (const ScanFormat format : {ScanFormat::automatic, ScanFormat::oxford, ScanFormat::npy})
    EXPECT_EQ(parse_scan_format(to_string(format)), format);
  EXPECT_STREQ(to_string(ScanFormat::automatic), "auto");
  EXPECT_EQ(parse_scan_format("oxford"), ScanFormat::oxford);
}

TEST(ScanFormatTest, RejectsUnknownNamesAsConfigErrors) {
  try {
    parse_scan_format("png");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.field(), "format");
    EXPECT_EQ(error.value(), "png");
    EXPECT_NE(std::string(error.what()).find("auto, oxford, npy"), std::string::npos);
  }
  EXPECT_THROW(parse_scan_format(""), ConfigError);
  EXPECT_THROW(parse_scan_format("Oxford"), ConfigError);
}

// --- read_scan

// The content decides, not the name: both files carry the other's extension.
TEST_F(ScanFileTest, AutomaticFormatFollowsTheContent) {
  const ScanU8 scan = small_scan();
  write_oxford_png(file("really-a-png.npy"), scan);
  const AnyScan from_png = read_scan(file("really-a-png.npy"));
  ASSERT_TRUE(std::holds_alternative<ScanU8>(from_png));
  EXPECT_EQ(std::get<ScanU8>(from_png).data, scan.data);
  EXPECT_EQ(std::get<ScanU8>(from_png).timestamps_us, scan.timestamps_us);

  write_npy(file("really-npy.png"), scan.data.data(), 6, 4);
  const AnyScan from_npy = read_scan(file("really-npy.png"));
  ASSERT_TRUE(std::holds_alternative<ScanU8>(from_npy));
  EXPECT_EQ(std::get<ScanU8>(from_npy).data, scan.data);

  const std::vector<float> f32 = {0.25f, 0.5f, 0.75f, 1.0f};
  write_npy(file("f32.bin"), f32.data(), 2, 2);
  const AnyScan from_f32 = read_scan(file("f32.bin"));
  ASSERT_TRUE(std::holds_alternative<ScanF32>(from_f32));
  EXPECT_EQ(std::get<ScanF32>(from_f32).data, f32);
}

TEST_F(ScanFileTest, AutomaticFormatRejectsUnknownEmptyAndMissingFiles) {
  write_raw(file("scan.csv"), "azimuth,bin,value\n");
  expect_io_error([&] { read_scan(file("scan.csv")); }, file("scan.csv"),
                  {"unknown scan format (expected an Oxford radar PNG or a .npy file)"});
  write_raw(file("empty.png"), "");
  expect_io_error([&] { read_scan(file("empty.png")); }, file("empty.png"), {"file is empty"});
  expect_io_error([&] { read_scan(file("missing.png")); }, file("missing.png"),
                  {"does not exist"});
}

TEST_F(ScanFileTest, ExplicitFormatMustMatchTheContent) {
  const ScanU8 scan = small_scan();
  write_oxford_png(file("scan.png"), scan);
  write_npy(file("scan.npy"), scan.data.data(), 6, 4);
  ScanReadOptions options;
  options.format = ScanFormat::npy;
  expect_io_error([&] { read_scan(file("scan.png"), options); }, file("scan.png"),
                  {"not a .npy file"});
  EXPECT_NO_THROW(read_scan(file("scan.npy"), options));
  options.format = ScanFormat::oxford;
  expect_io_error([&] { read_scan(file("scan.npy"), options); }, file("scan.npy"),
                  {"not a PNG file"});
  EXPECT_NO_THROW(read_scan(file("scan.png"), options));
}

TEST_F(ScanFileTest, ExpectedBinsAndResolutionApplyToBothFormats) {
  const ScanU8 scan = small_scan();
  write_oxford_png(file("scan.png"), scan);
  write_npy(file("scan.npy"), scan.data.data(), 6, 4);
  ScanReadOptions options;
  options.expected_bins = 3768;
  for (const char* name : {"scan.png", "scan.npy"})
    expect_io_error([&] { read_scan(file(name), options); }, file(name),
                    {"has 4 bins, expected 3768"});

  options.expected_bins = 4;
  options.resolution_m = 0.0596;
  for (const char* name : {"scan.png", "scan.npy"}) {
    const AnyScan read = read_scan(file(name), options);
    EXPECT_DOUBLE_EQ(std::get<ScanU8>(read).resolution_m, 0.0596) << name;
  }
  options.resolution_m = -1.0;
  EXPECT_THROW(read_scan(file("scan.npy"), options), ConfigError);
  EXPECT_THROW(read_scan(file("scan.png"), options), ConfigError);
}

// --- atomic writes

TEST_F(AtomicFileTest, WritesThroughAHiddenTemporaryInTheSameDirectory) {
  const fs::path target = file("out.csv");
  fs::path seen;
  write_atomically(target, [&](const fs::path& temp) {
    seen = temp;
    EXPECT_EQ(temp.parent_path(), target.parent_path());
    EXPECT_EQ(temp.filename().string().rfind(".out.csv.tmp.", 0), 0u) << temp;
    EXPECT_FALSE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(target));  // nothing visible until the rename
    std::ofstream(temp) << "a,b\n";
  });
  EXPECT_EQ(read_raw(target), "a,b\n");
  EXPECT_FALSE(fs::exists(seen));
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFileTest, AThrowingWriterLeavesNeitherTargetNorTemporary) {
  const fs::path target = file("out.csv");
  expect_io_error(
      [&] {
        write_atomically(target, [](const fs::path& temp) {
          std::ofstream(temp) << "half of it";
          throw std::runtime_error("simulated failure");
        });
      },
      target, {"simulated failure"});
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(AtomicFileTest, AThrowingWriterLeavesAnExistingTargetUntouched) {
  const fs::path target = file("out.csv");
  write_raw(target, "old content");
  expect_io_error(
      [&] {
        write_atomically(target, [](const fs::path& temp) {
          std::ofstream(temp) << "new";
          throw IoError(temp.string(), "disk full");
        });
      },
      target, {"disk full"});
  EXPECT_EQ(read_raw(target), "old content");
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.csv"});
}

TEST_F(AtomicFileTest, AnIoErrorAboutAnotherFileIsPassedOnUnchanged) {
  const fs::path other = file("input.png");
  expect_io_error(
      [&] {
        write_atomically(file("out.csv"),
                         [&](const fs::path&) { throw IoError(other.string(), "is corrupt"); });
      },
      other, {"is corrupt"});
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(AtomicFileTest, AFailedRenameRemovesTheTemporary) {
  const fs::path target = file("occupied");
  fs::create_directories(target / "child");  // a non-empty directory cannot be replaced
  expect_io_error([&] { write_text_atomically(target, "text"); }, target,
                  {"cannot replace"});
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"occupied"});
  EXPECT_TRUE(fs::is_directory(target / "child"));
}

TEST_F(AtomicFileTest, AWriterThatCreatesNothingIsAnError) {
  expect_io_error([&] { write_atomically(file("out.csv"), [](const fs::path&) {}); },
                  file("out.csv"), {"cannot replace"});
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(AtomicFileTest, RejectsATargetWithoutAFileName) {
  const fs::path target = dir_ / "";
  expect_io_error([&] { write_text_atomically(target, "x"); }, target, {"no file name"});
}

TEST_F(AtomicFileTest, WriteTextReplacesTheContent) {
  const fs::path target = file("metrics.csv");
  write_text_atomically(target, "first\n");
  write_text_atomically(target, "second,line\n");
  EXPECT_EQ(read_raw(target), "second,line\n");
  write_text_atomically(target, "");
  EXPECT_EQ(read_raw(target), "");
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"metrics.csv"});
}

TEST_F(AtomicFileTest, ReadFileBytesReadsAllOrAPrefix) {
  write_raw(file("data"), std::string("\x00\x01\x02\x03\x04", 5));
  EXPECT_EQ(read_file_bytes(file("data")), (std::vector<std::uint8_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(read_file_bytes(file("data"), 2), (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(read_file_bytes(file("data"), 99).size(), 5u);
  write_raw(file("empty"), "");
  EXPECT_TRUE(read_file_bytes(file("empty")).empty());
  expect_io_error([&] { read_file_bytes(file("missing")); }, file("missing"),
                  {"file does not exist"});
  expect_io_error([&] { read_file_bytes(dir_); }, dir_, {"is a directory"});
}

}  // namespace
}  // namespace bfar::io
