// Tests of the .npy reader and writer: round trips, numpy's exact header
// bytes, every header version, and each malformed file giving an IoError that
// names the file and the problem.
#include "bfar/io/npy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "bfar/core/error.hpp"
#include "io_test_support.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

class NpyTest : public test::ScratchDirTest {};

using test::entries;
using test::expect_io_error;
using test::read_raw;
using test::write_raw;

// A .npy file made by hand: `dict` as the header (no alignment: readers
// must not require it), then `data`.
std::string npy_bytes(std::string_view dict, std::string_view data, int major = 1) {
  std::string header(dict);
  header += '\n';
  std::string bytes("\x93NUMPY", 6);
  bytes += static_cast<char>(major);
  bytes += '\0';
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  for (std::size_t i = 0; i < length_bytes; ++i)
    bytes += static_cast<char>((header.size() >> (8 * i)) & 0xFF);
  return bytes + header + std::string(data);
}

std::string u8_dict(std::string_view shape) {
  return "{'descr': '|u1', 'fortran_order': False, 'shape': " + std::string(shape) + ", }";
}

TEST_F(NpyTest, RoundTripUint8) {
  constexpr std::size_t rows = 3, cols = 5;
  std::vector<std::uint8_t> data(rows * cols);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const fs::path path = file("u8.npy");
  write_npy(path, data.data(), rows, cols);

  const NpyArray array = read_npy(path);
  EXPECT_EQ(array.dtype, NpyDType::u8);
  EXPECT_EQ(array.rows, rows);
  EXPECT_EQ(array.cols, cols);
  EXPECT_EQ(array.u8, data);
  EXPECT_TRUE(array.f32.empty());
}

TEST_F(NpyTest, RoundTripFloat32OddSizeIsBitExact) {
  constexpr std::size_t rows = 7, cols = 13;
  std::vector<float> data(rows * cols);
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = static_cast<float>(std::sin(static_cast<double>(i)) * 1000.0);
  data[0] = -0.0f;
  data[1] = std::numeric_limits<float>::denorm_min();
  data[2] = std::numeric_limits<float>::max();
  data[3] = std::numeric_limits<float>::lowest();
  const fs::path path = file("f32.npy");
  write_npy(path, data.data(), rows, cols);

  const NpyArray array = read_npy(path);
  EXPECT_EQ(array.dtype, NpyDType::f32);
  EXPECT_EQ(array.rows, rows);
  EXPECT_EQ(array.cols, cols);
  ASSERT_EQ(array.f32.size(), data.size());
  EXPECT_EQ(std::memcmp(array.f32.data(), data.data(), data.size() * sizeof(float)), 0);
  EXPECT_TRUE(array.u8.empty());
}

TEST_F(NpyTest, RoundTripOneRowAndOneColumn) {
  const std::vector<std::uint8_t> row = {0, 1, 2, 3, 254, 255, 7, 8, 9};
  write_npy(file("row.npy"), row.data(), 1, row.size());
  const NpyArray one_row = read_npy(file("row.npy"));
  EXPECT_EQ(one_row.rows, 1u);
  EXPECT_EQ(one_row.cols, row.size());
  EXPECT_EQ(one_row.u8, row);

  const std::vector<float> column = {1.5f, -2.25f, 3.0f};
  write_npy(file("column.npy"), column.data(), column.size(), 1);
  const NpyArray one_column = read_npy(file("column.npy"));
  EXPECT_EQ(one_column.rows, column.size());
  EXPECT_EQ(one_column.cols, 1u);
  EXPECT_EQ(one_column.f32, column);
}

TEST_F(NpyTest, RoundTripEmptyArray) {
  write_npy(file("empty.npy"), static_cast<const float*>(nullptr), 0, 4);
  const NpyArray array = read_npy(file("empty.npy"));
  EXPECT_EQ(array.rows, 0u);
  EXPECT_EQ(array.cols, 4u);
  EXPECT_TRUE(array.f32.empty());
}

// numpy.save(np.zeros((2, 3), np.uint8)) writes exactly these 128 header
// bytes: magic, version 1.0, header length 118 (0x76), the dict with sorted
// keys, spaces up to byte 127 and a newline; the data starts at byte 128.
TEST_F(NpyTest, HeaderIsByteForByteWhatNumpyWrites) {
  const std::string dict_u8 = "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), }";
  const std::string dict_f32 = "{'descr': '<f4', 'fortran_order': False, 'shape': (400, 3768), }";
  const auto numpy_header = [](const std::string& dict) {
    std::string header("\x93NUMPY\x01\x00\x76\x00", 10);
    header += dict;
    header.append(127 - header.size(), ' ');
    return header + "\n";
  };

  const std::vector<std::uint8_t> u8 = {1, 2, 3, 4, 5, 6};
  write_npy(file("u8.npy"), u8.data(), 2, 3);
  const std::string bytes = read_raw(file("u8.npy"));
  ASSERT_EQ(bytes.size(), 128u + u8.size());
  EXPECT_EQ(bytes.substr(0, 128), numpy_header(dict_u8));
  EXPECT_EQ(bytes.substr(128), std::string("\x01\x02\x03\x04\x05\x06"));

  const std::vector<float> f32(400 * 3768, 0.5f);
  write_npy(file("f32.npy"), f32.data(), 400, 3768);
  const std::string big = read_raw(file("f32.npy"));
  ASSERT_EQ(big.size(), 128u + f32.size() * sizeof(float));
  EXPECT_EQ(big.substr(0, 128), numpy_header(dict_f32));
}

TEST_F(NpyTest, DataStartsAtAMultipleOf64Bytes) {
  for (const std::size_t rows : {1u, 9u, 10u, 99999u}) {
    const std::vector<std::uint8_t> data(rows * 3, 7);
    const fs::path path = file("a" + std::to_string(rows) + ".npy");
    write_npy(path, data.data(), rows, 3);
    const std::string bytes = read_raw(path);
    const std::size_t header_size = static_cast<unsigned char>(bytes[8]) +
                                    256u * static_cast<unsigned char>(bytes[9]);
    EXPECT_EQ((10 + header_size) % 64, 0u) << rows;
    EXPECT_EQ(bytes[10 + header_size - 1], '\n') << rows;
    EXPECT_EQ(bytes.size(), 10 + header_size + data.size()) << rows;
  }
}

TEST_F(NpyTest, ReadsVersion2And3Headers) {
  for (const int major : {2, 3}) {
    const fs::path path = file("v" + std::to_string(major) + ".npy");
    write_raw(path, npy_bytes(u8_dict("(2, 2)"), std::string("\x01\x02\x03\x04", 4), major));
    const NpyArray array = read_npy(path);
    EXPECT_EQ(array.rows, 2u) << major;
    EXPECT_EQ(array.cols, 2u) << major;
    EXPECT_EQ(array.u8, (std::vector<std::uint8_t>{1, 2, 3, 4})) << major;
  }
}

// Other writers (and numpy itself, over the years) vary the dict's layout.
TEST_F(NpyTest, AcceptsHeaderVariantsNumpyAccepts) {
  const std::string data("\x01\x02\x03\x04\x05\x06", 6);
  const std::vector<std::string> dicts = {
      "{'shape': (2, 3), 'fortran_order': False, 'descr': '|u1'}",
      "{\"descr\": \"<u1\", \"fortran_order\": False, \"shape\": (2, 3)}",
      "{'descr':'|u1','fortran_order':False,'shape':(2L, 3L),}",
      "  { 'descr' : '|u1' ,\n 'fortran_order' : False , 'shape' : ( 2 , 3 , ) , }  ",
  };
  for (std::size_t i = 0; i < dicts.size(); ++i) {
    const fs::path path = file("variant" + std::to_string(i) + ".npy");
    write_raw(path, npy_bytes(dicts[i], data));
    const NpyArray array = read_npy(path);
    EXPECT_EQ(array.rows, 2u) << dicts[i];
    EXPECT_EQ(array.cols, 3u) << dicts[i];
    EXPECT_EQ(array.u8.size(), 6u) << dicts[i];
  }
}

TEST_F(NpyTest, RejectsMissingFileAndDirectory) {
  expect_io_error([&] { read_npy(file("missing.npy")); }, file("missing.npy"),
                  {"does not exist"});
  expect_io_error([&] { read_npy(dir_); }, dir_, {"is a directory"});
}

TEST_F(NpyTest, RejectsEmptyFile) {
  write_raw(file("empty.npy"), "");
  expect_io_error([&] { read_npy(file("empty.npy")); }, file("empty.npy"), {"file is empty"});
}

TEST_F(NpyTest, RejectsBadMagic) {
  write_raw(file("zip.npy"), std::string("PK\x03\x04", 4) + " not numpy at all");
  expect_io_error([&] { read_npy(file("zip.npy")); }, file("zip.npy"),
                  {"not a .npy file", "bad magic"});
}

TEST_F(NpyTest, RejectsUnsupportedVersion) {
  std::string bytes = npy_bytes(u8_dict("(1, 1)"), "x");
  bytes[6] = '\x04';
  write_raw(file("v4.npy"), bytes);
  expect_io_error([&] { read_npy(file("v4.npy")); }, file("v4.npy"),
                  {"unsupported .npy format version 4.0", "1.0, 2.0 or 3.0"});
  bytes[6] = '\x01';
  bytes[7] = '\x01';
  write_raw(file("v1.1.npy"), bytes);
  expect_io_error([&] { read_npy(file("v1.1.npy")); }, file("v1.1.npy"), {"version 1.1"});
}

TEST_F(NpyTest, RejectsTruncatedHeader) {
  const std::string full = npy_bytes(u8_dict("(2, 3)"), "abcdef");
  write_raw(file("prefix.npy"), full.substr(0, 7));
  expect_io_error([&] { read_npy(file("prefix.npy")); }, file("prefix.npy"),
                  {"truncated header"});
  write_raw(file("length.npy"), full.substr(0, 9));
  expect_io_error([&] { read_npy(file("length.npy")); }, file("length.npy"),
                  {"truncated header"});
  write_raw(file("dict.npy"), full.substr(0, 40));
  expect_io_error([&] { read_npy(file("dict.npy")); }, file("dict.npy"),
                  {"truncated header", "only 30 follow"});
}

TEST_F(NpyTest, RejectsMalformedHeaderDict) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)", "expected ',' or '}'"},
      {"'descr': '|u1'", "must start with '{'"},
      {"{'descr': '|u1', 'fortran_order': False}", "missing key 'shape'"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3), 'extra': 1}",
       "unexpected key 'extra'"},
      {"{'descr': '|u1', 'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)}",
       "duplicate key 'descr'"},
      {"{'descr': '|u1', 'fortran_order': 0, 'shape': (2, 3)}", "must be True or False"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, -3)}", "non-negative integers"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': [2, 3]}", "must be a tuple"},
      {"{'descr' '|u1', 'fortran_order': False, 'shape': (2, 3)}", "expected ':' after key"},
      {"{'descr': '|u1, 'fortran_order': False, 'shape': (2, 3)}", "after the value of 'descr'"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3", "expected ',' or ')'"},
      {"{'descr': '|u1', 'fortran_order': False, 'shape': (2, 3)} junk", "after the closing"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path path = file("bad" + std::to_string(i) + ".npy");
    write_raw(path, npy_bytes(cases[i].first, "abcdef"));
    expect_io_error([&] { read_npy(path); }, path,
                    {"malformed header dict", cases[i].second});
  }
}

TEST_F(NpyTest, RejectsUnsupportedDtypesNamingThem) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"'<f8'", "dtype '<f8' is not supported: expected uint8 ('|u1') or float32 ('<f4')"},
      {"'<i2'", "dtype '<i2' is not supported"},
      {"'>f4'", "dtype '>f4' (big-endian) is not supported"},
      {"'|b1'", "dtype '|b1' is not supported"},
      {"[('x', '<i4'), ('y', '<f4')]", "structured dtype [('x', '<i4'), ('y', '<f4')]"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path path = file("dtype" + std::to_string(i) + ".npy");
    write_raw(path, npy_bytes("{'descr': " + cases[i].first +
                                  ", 'fortran_order': False, 'shape': (2, 3), }",
                              std::string(48, '\0')));
    expect_io_error([&] { read_npy(path); }, path, {cases[i].second});
  }
}

TEST_F(NpyTest, RejectsArraysThatAreNot2D) {
  write_raw(file("1d.npy"), npy_bytes(u8_dict("(6,)"), "abcdef"));
  expect_io_error([&] { read_npy(file("1d.npy")); }, file("1d.npy"),
                  {"has shape (6,) (1-D)", "expected a 2-D array"});
  write_raw(file("3d.npy"), npy_bytes(u8_dict("(1, 2, 3)"), "abcdef"));
  expect_io_error([&] { read_npy(file("3d.npy")); }, file("3d.npy"),
                  {"has shape (1, 2, 3) (3-D)"});
  write_raw(file("0d.npy"), npy_bytes(u8_dict("()"), "a"));
  expect_io_error([&] { read_npy(file("0d.npy")); }, file("0d.npy"), {"has shape () (0-D)"});
}

TEST_F(NpyTest, RejectsFortranOrder) {
  write_raw(file("f.npy"),
            npy_bytes("{'descr': '|u1', 'fortran_order': True, 'shape': (2, 3), }", "abcdef"));
  expect_io_error([&] { read_npy(file("f.npy")); }, file("f.npy"), {"Fortran order"});
}

TEST_F(NpyTest, RejectsDataShorterOrLongerThanTheShape) {
  const std::vector<float> data(6, 1.0f);
  write_npy(file("full.npy"), data.data(), 2, 3);
  const std::string full = read_raw(file("full.npy"));

  write_raw(file("short.npy"), full.substr(0, full.size() - 3));
  expect_io_error([&] { read_npy(file("short.npy")); }, file("short.npy"),
                  {"data is truncated", "(2, 3)", "needs 24 data bytes", "has 21"});
  write_raw(file("long.npy"), full + "xy");
  expect_io_error([&] { read_npy(file("long.npy")); }, file("long.npy"),
                  {"longer than the shape says", "has 26"});
}

TEST_F(NpyTest, RejectsAShapeTooLargeToAddressWithoutAllocating) {
  write_raw(file("huge.npy"), npy_bytes(u8_dict("(18446744073709551615, 2)"), "ab"));
  expect_io_error([&] { read_npy(file("huge.npy")); }, file("huge.npy"), {"too large"});
}

TEST_F(NpyTest, ReadsAScanWithEvenlySpacedAzimuths) {
  const std::vector<std::uint8_t> data = {1, 2, 3, 4, 5, 6, 7, 8};
  write_npy(file("scan.npy"), data.data(), 4, 2);
  const AnyScan any = read_npy_scan(file("scan.npy"), 0.05);
  ASSERT_TRUE(std::holds_alternative<ScanU8>(any));
  const ScanU8& scan = std::get<ScanU8>(any);
  EXPECT_EQ(scan.azimuths, 4u);
  EXPECT_EQ(scan.bins, 2u);
  EXPECT_EQ(scan.data, data);
  EXPECT_DOUBLE_EQ(scan.resolution_m, 0.05);
  ASSERT_EQ(scan.angles_rad.size(), 4u);
  for (std::size_t a = 0; a < 4; ++a) EXPECT_EQ(scan.angles_rad[a], evenly_spaced_angle(a, 4));
  EXPECT_EQ(scan.timestamps_us, (std::vector<std::int64_t>(4, 0)));
  EXPECT_EQ(scan.valid, (std::vector<std::uint8_t>(4, 1)));

  const std::vector<float> f32 = {0.5f, 1.5f, 2.5f};
  write_npy(file("f32.npy"), f32.data(), 1, 3);
  const AnyScan any_f32 = read_npy_scan(file("f32.npy"), 0.0438);
  ASSERT_TRUE(std::holds_alternative<ScanF32>(any_f32));
  EXPECT_EQ(std::get<ScanF32>(any_f32).data, f32);
  EXPECT_EQ(std::get<ScanF32>(any_f32).azimuths, 1u);
}

TEST_F(NpyTest, ScanRejectsNaNAndInfNamingRowAndColumn) {
  std::vector<float> data(2 * 4, 1.0f);
  data[1 * 4 + 2] = std::numeric_limits<float>::quiet_NaN();
  write_npy(file("nan.npy"), data.data(), 2, 4);
  expect_io_error([&] { read_npy_scan(file("nan.npy"), 0.0438); }, file("nan.npy"),
                  {"nan", "row 1, column 2", "finite"});

  data[1 * 4 + 2] = 1.0f;
  data[3] = -std::numeric_limits<float>::infinity();
  write_npy(file("inf.npy"), data.data(), 2, 4);
  expect_io_error([&] { read_npy_scan(file("inf.npy"), 0.0438); }, file("inf.npy"),
                  {"-inf", "row 0, column 3"});
  // The plain array reader has no opinion on values.
  EXPECT_NO_THROW(read_npy(file("inf.npy")));
}

TEST_F(NpyTest, ScanRejectsEmptyArraysAndBadResolution) {
  write_npy(file("empty.npy"), static_cast<const std::uint8_t*>(nullptr), 0, 5);
  expect_io_error([&] { read_npy_scan(file("empty.npy"), 0.0438); }, file("empty.npy"),
                  {"(0, 5)", "at least one azimuth"});
  try {
    read_npy_scan(file("empty.npy"), -1.0);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.field(), "resolution_m");
  }
}

TEST_F(NpyTest, WriterRejectsNullData) {
  EXPECT_THROW(write_npy(file("null.npy"), static_cast<const float*>(nullptr), 2, 2), InputError);
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(NpyTest, WriterFailureNamesTheTargetAndLeavesNothing) {
  const std::vector<std::uint8_t> data(4, 1);
  const fs::path target = dir_ / "no-such-dir" / "out.npy";
  expect_io_error([&] { write_npy(target, data.data(), 2, 2); }, target, {"cannot create"});
  EXPECT_TRUE(entries(dir_).empty());
}

TEST_F(NpyTest, WriterReplacesAnExistingFileAndLeavesNoTemporary) {
  write_raw(file("out.npy"), "old content");
  const std::vector<std::uint8_t> data = {9, 8, 7, 6};
  write_npy(file("out.npy"), data.data(), 2, 2);
  EXPECT_EQ(read_npy(file("out.npy")).u8, data);
  EXPECT_EQ(entries(dir_), std::vector<std::string>{"out.npy"});
}

}  // namespace
}  // namespace bfar::io
