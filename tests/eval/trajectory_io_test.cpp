// Trajectory files: round trips in every format, hand-written lines of each
// (Boreas' inverse convention, TUM quaternions, 3-D poses projected to
// SE(2)), exact TUM timestamps, and every malformed file giving an IoError
// that names the file and the line.
#include "bfar/eval/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../io/io_test_support.hpp"
#include "bfar/eval/se2_conversions.hpp"
#include "bfar/core/error.hpp"
#include "eval_test_support.hpp"

namespace bfar::eval {
namespace {

namespace fs = std::filesystem;
using io::test::expect_io_error;
using io::test::read_raw;
using io::test::write_raw;
using test::kPi;

class TrajectoryFiles : public io::test::ScratchDirTest {};

Trajectory sample() {
  Trajectory t = test::with_stamps(test::circle(25, 7.5, 20), 1'600'000'000'123'456, 250'000);
  t.poses[3] = {-1234.5, 0.25, -kPi + 1e-9};  // near the wrap-around
  return t;
}

void expect_same(const Trajectory& a, const Trajectory& b, bool stamps) {
  ASSERT_EQ(a.size(), b.size());
  if (stamps) {
    EXPECT_EQ(a.stamps_us, b.stamps_us);
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.poses[i].x, b.poses[i].x, 1e-9) << i;
    EXPECT_NEAR(a.poses[i].y, b.poses[i].y, 1e-9) << i;
    EXPECT_NEAR(std::remainder(a.poses[i].yaw - b.poses[i].yaw, 2 * kPi), 0.0, 1e-12) << i;
  }
}

TEST_F(TrajectoryFiles, RoundTripEveryFormat) {
  const Trajectory t = sample();
  for (const TrajectoryFormat f :
       {TrajectoryFormat::kitti, TrajectoryFormat::tum, TrajectoryFormat::boreas}) {
    const fs::path path = file(std::string("t.") + std::string(format_name(f)));
    write_trajectory(path, t, f);
    EXPECT_EQ(detect_trajectory_format(path), f);
    const Trajectory back = read_trajectory(path, f);
    expect_same(t, back, has_timestamps(f));
    EXPECT_EQ(back.has_stamps(), has_timestamps(f));
  }
  EXPECT_EQ(io::test::entries(dir_).size(), 3u);  // no temporary files left
}

TEST_F(TrajectoryFiles, KittiLineIsWorldFromRadar) {
  const Trajectory t{{}, {{1.0, 2.0, kPi / 2}}};
  EXPECT_EQ(format_trajectory(t, TrajectoryFormat::kitti),
            "6.123233995736766e-17 -1 0 1 1 6.123233995736766e-17 0 2 0 0 1 0\n");
}

TEST_F(TrajectoryFiles, BoreasStoresTheInverse) {
  // T_{world<-i} = (1, 2, 90 deg): R = [0 -1; 1 0]. Boreas holds
  // T_{i<-world} = [R^T | -R^T t] = [0 1 0 -2; -1 0 0 1; 0 0 1 0].
  const Trajectory t = parse_trajectory("1000 0 1 0 -2 -1 0 0 1 0 0 1 0\n",
                                        TrajectoryFormat::boreas, "b.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.stamps_us[0], 1000);
  EXPECT_NEAR(t.poses[0].x, 1.0, 1e-15);
  EXPECT_NEAR(t.poses[0].y, 2.0, 1e-15);
  EXPECT_NEAR(t.poses[0].yaw, kPi / 2, 1e-15);
  const std::string text = format_trajectory(t, TrajectoryFormat::boreas);
  const Trajectory again = parse_trajectory(text, TrajectoryFormat::boreas, "b.txt");
  expect_same(t, again, true);
  EXPECT_EQ(text.substr(0, 5), "1000 ");
}

TEST_F(TrajectoryFiles, TumQuaternionsAndExactSeconds) {
  // yaw 90 deg: q = (0, 0, sin 45, cos 45); any non-zero norm; a comment line.
  const Trajectory t = parse_trajectory(
      "# timestamp tx ty tz qx qy qz qw\n"
      "1305031102.175304 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n"
      "1305031102.2 4 5 6 0 0 -2 0\n"  // |q| = 2, 180 deg
      "\n"
      "1305031102.2000005 0 0 0 0 0 0 1\n",  // rounds to ...200001
      TrajectoryFormat::tum, "t.txt");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.stamps_us[0], 1305031102175304);
  EXPECT_EQ(t.stamps_us[1], 1305031102200000);
  EXPECT_EQ(t.stamps_us[2], 1305031102200001);
  EXPECT_NEAR(t.poses[0].yaw, kPi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(t.poses[0].x, 1.0);
  EXPECT_DOUBLE_EQ(t.poses[0].y, 2.0);  // z ignored
  EXPECT_NEAR(std::abs(t.poses[1].yaw), kPi, 1e-15);
  const std::string text = format_trajectory(t, TrajectoryFormat::tum);
  EXPECT_EQ(text.substr(0, text.find(' ')), "1305031102.175304");
  EXPECT_NE(text.find("\n1305031102.200001 "), std::string::npos) << text;
  // The yaw of a quaternion with roll and pitch is the projection's.
  const double roll = 0.1, pitch = -0.2, yaw = 1.3;
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2), cp = std::cos(pitch / 2),
               sp = std::sin(pitch / 2), cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  const Quaternion q{sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy};  // ZYX
  EXPECT_NEAR(quaternion_yaw(q), yaw, 1e-12);
}

// Found by fuzz/fuzz_trajectory.cpp: finite numbers near the largest double
// overflowed inside the conversion (a NaN or wrong yaw, an infinite position).
TEST_F(TrajectoryFiles, HugeFiniteValuesGiveTheirPoseOrAClearError) {
  // |q| overflows a double, but q is still yaw 90 deg.
  const Trajectory t =
      parse_trajectory("1 4 5 6 0 0 1e308 1e308\n", TrajectoryFormat::tum, "t.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t.poses[0].yaw, kPi / 2, 1e-15);
  const Trajectory fuzz_input =
      parse_trajectory("1 1 0 0 0 01e308 10 0\n", TrajectoryFormat::tum, "t.txt");
  EXPECT_TRUE(std::isfinite(fuzz_input.poses[0].yaw));
  // Boreas' inverse of a 45-degree pose 1.7e308 m out is beyond a double.
  const fs::path path = file("far.txt");
  write_raw(path, "1 0.7071067811865476 -0.7071067811865476 0 1.7e308 0.7071067811865476 "
                  "0.7071067811865476 0 1.7e308 0 0 1 0\n");
  expect_io_error([&] { read_trajectory(path, TrajectoryFormat::boreas); }, path,
                  {"line 1", "not finite"});
}

TEST_F(TrajectoryFiles, ThreeDimensionalKittiPoseIsProjected) {
  // R = Rz(0.5) Ry(0.3): the x axis keeps the heading 0.5 in the x-y plane.
  const double a = 0.5, b = 0.3;
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
  const Matrix3x4 m = {ca * cb, -sa, ca * sb, 10.0,  //
                       sa * cb, ca,  sa * sb, 20.0,  //
                       -sb,     0.0, cb,      -3.0};
  std::string line;
  for (double v : m) line += number_text(v) + " ";
  const Trajectory t = parse_trajectory(line + "\n", TrajectoryFormat::kitti, "k.txt");
  EXPECT_NEAR(t.poses[0].yaw, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(t.poses[0].x, 10.0);
  EXPECT_DOUBLE_EQ(t.poses[0].y, 20.0);
  EXPECT_TRUE(t.stamps_us.empty());
  // Commas separate as well as spaces.
  std::string csv;
  for (double v : to_matrix3x4({1, 2, 0.25})) csv += number_text(v) + ",";
  EXPECT_NEAR(parse_trajectory(csv, TrajectoryFormat::kitti, "k.csv").poses[0].yaw, 0.25, 1e-15);
}

TEST_F(TrajectoryFiles, MalformedFilesNameTheLine) {
  const auto fails = [&](const std::string& content, TrajectoryFormat f,
                         std::initializer_list<std::string_view> words) {
    const fs::path path = file("bad.txt");
    write_raw(path, content);
    expect_io_error([&] { read_trajectory(path, f); }, path, words);
  };
  const std::string kitti_line = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  fails(kitti_line + kitti_line + "1 0 0 0 0 1 0 0 0 0 1\n", TrajectoryFormat::kitti,
        {"line 3: expected 12 numbers, got 11"});
  fails(kitti_line + "1 0 0 0 0 1 0 0 0 0 1 x\n", TrajectoryFormat::kitti,
        {"line 2: value 12 ('x') is not a number"});
  fails("1 0 0 nan 0 1 0 0 0 0 1 0\n", TrajectoryFormat::kitti, {"line 1", "not finite", "nan"});
  fails("2 0 0 0 0 1 0 0 0 0 1 0\n", TrajectoryFormat::kitti, {"line 1", "not orthonormal"});
  fails("-1 0 0 0 0 1 0 0 0 0 1 0\n", TrajectoryFormat::kitti, {"line 1", "reflection"});
  fails("", TrajectoryFormat::kitti, {"no poses"});
  fails("# only a comment\n\n", TrajectoryFormat::tum, {"no poses"});
  fails("1.0 0 0 0 0 0 0 1\n1.0 1 0 0 0 0 0 1\n", TrajectoryFormat::tum,
        {"line 2: timestamp 1000000 us is not after the previous one"});
  fails("abc 0 0 0 0 0 0 1\n", TrajectoryFormat::tum, {"line 1: timestamp 'abc'"});
  fails("1.0 0 0 0 0 0 0 0\n", TrajectoryFormat::tum, {"line 1: the quaternion is zero"});
  fails("1.5 1 0 0 0 0 1 0 0 0 0 1 0\n", TrajectoryFormat::boreas,
        {"line 1: timestamp '1.5' is not an integer number of microseconds"});
  // Two signs (found by fuzz_trajectory: "+-54713104646606586" overflowed the
  // conversion to microseconds, UB that UBSan reported).
  fails("+-54713104646606586 0 0 0 0 0 0 1\n", TrajectoryFormat::tum,
        {"line 1: timestamp '+-54713104646606586' is not a finite number of seconds"});
  fails("-+1.5 0 0 0 0 0 0 1\n", TrajectoryFormat::tum, {"line 1: timestamp '-+1.5'"});
  fails("+-15 1 0 0 0 0 1 0 0 0 0 1 0\n", TrajectoryFormat::boreas,
        {"line 1: timestamp '+-15' is not an integer number of microseconds"});
  expect_io_error([&] { read_trajectory(file("missing.txt"), TrajectoryFormat::kitti); },
                  file("missing.txt"), {"does not exist"});
  write_raw(file("seven.txt"), "1 2 3 4 5 6 7\n");
  expect_io_error([&] { detect_trajectory_format(file("seven.txt")); }, file("seven.txt"),
                  {"line 1: 7 numbers match no trajectory format"});
}

TEST_F(TrajectoryFiles, WritersRejectWhatTheyCannotStoreAndLeaveNothing) {
  const fs::path path = file("out.txt");
  Trajectory no_stamps{{}, test::straight_line(3)};
  EXPECT_THROW(write_trajectory(path, no_stamps, TrajectoryFormat::tum), InputError);
  Trajectory nan = sample();
  nan.poses[2].y = std::nan("");
  EXPECT_THROW(write_trajectory(path, nan, TrajectoryFormat::kitti), InputError);
  EXPECT_FALSE(fs::exists(path));
  // A failed write leaves an existing file as it was.
  write_raw(path, "old\n");
  expect_io_error([&] { write_trajectory(dir_ / "no-such-dir" / "t.txt", sample(),
                                         TrajectoryFormat::kitti); },
                  dir_ / "no-such-dir" / "t.txt", {"cannot create"});
  EXPECT_THROW(write_trajectory(path, nan, TrajectoryFormat::kitti), InputError);
  EXPECT_EQ(read_raw(path), "old\n");
  EXPECT_EQ(io::test::entries(dir_).size(), 1u);
  EXPECT_THROW(parse_trajectory_format("csv"), ConfigError);
}

}  // namespace
}  // namespace bfar::eval
