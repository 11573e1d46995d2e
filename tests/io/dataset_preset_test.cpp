// Dataset presets, the SE(3) helpers behind the ground truth, and the small
// parsers of folder names and stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bfar/io/dataset_layout.hpp"
#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/rigid3.hpp"
#include "bfar/core/error.hpp"
#include "../test_units.hpp"

namespace bfar::io {
namespace {

using bfar::test::kPi;

TEST(DatasetPresetTest, NamesParseAndPrintBack) {
  for (const DatasetFormat f : {DatasetFormat::oxford, DatasetFormat::boreas, DatasetFormat::mulran,
                                DatasetFormat::radiate})
    EXPECT_EQ(parse_dataset_format(to_string(f)), f);
  try {
    parse_dataset_format("kitti");
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "format");
    EXPECT_EQ(e.value(), "kitti");
  }
}

TEST(DatasetPresetTest, PresetValuesAreTheDatasets) {
  const DatasetPreset oxford = oxford_preset();
  EXPECT_EQ(oxford.resolution_m, 0.0438);
  EXPECT_EQ(oxford.bins, 3768u);
  EXPECT_EQ(oxford.azimuths, 400u);
  EXPECT_EQ(oxford.sweep, SweepDirection::encoder);
  EXPECT_EQ(oxford.layout, RowLayout::navtech_rows);
  EXPECT_EQ(oxford.flag_byte, FlagByte::valid);
  EXPECT_EQ(oxford.stamp_unit, StampUnit::microseconds);

  const DatasetPreset mulran = mulran_preset();
  EXPECT_EQ(mulran.resolution_m, 0.0595238);
  EXPECT_EQ(mulran.bins, 3360u);
  EXPECT_EQ(mulran.sweep, SweepDirection::negated);
  EXPECT_EQ(mulran.layout, RowLayout::range_rows);
  EXPECT_EQ(mulran.stamp_unit, StampUnit::nanoseconds);
  EXPECT_DOUBLE_EQ(mulran.sensor_in_vehicle.x, 1.50);
  EXPECT_DOUBLE_EQ(mulran.sensor_in_vehicle.yaw, 0.9 * kPi / 180.0);

  const DatasetPreset radiate = radiate_preset();
  EXPECT_EQ(radiate.resolution_m, 0.173611);
  EXPECT_EQ(radiate.bins, 576u);
  EXPECT_EQ(radiate.stamp_unit, StampUnit::seconds);
  EXPECT_EQ(radiate.layout, RowLayout::range_rows);
}

TEST(DatasetPresetTest, BoreasResolutionFollowsTheUpgradeDateAndRas6TheBinCount) {
  EXPECT_EQ(boreas_preset(kBoreasUpgradeUnixTime - 1).resolution_m, 0.0596);
  EXPECT_EQ(boreas_preset(kBoreasUpgradeUnixTime - 1).bins, 3360u);
  EXPECT_EQ(boreas_preset(kBoreasUpgradeUnixTime).resolution_m, 0.04381);
  const DatasetPreset rt = boreas_preset_for(1733249256, 6848);
  EXPECT_EQ(rt.name, "boreas-rt");
  EXPECT_EQ(rt.flag_byte, FlagByte::chirp);
  EXPECT_EQ(rt.range_offset_m, -0.31);
  EXPECT_EQ(rt.resolution_m, 0.0438);
  // A 6848-bin scan from the original Boreas period is not a RAS6 scan.
  EXPECT_EQ(boreas_preset_for(kBoreasUpgradeUnixTime + 100, 6848).flag_byte, FlagByte::valid);
  EXPECT_EQ(boreas_preset_for(1606417230, 3360).name, "boreas-cir204");
}

TEST(DatasetPresetTest, StampUnitsConvertToMicroseconds) {
  EXPECT_EQ(stamp_to_us(1566535000123456789, StampUnit::nanoseconds), 1566535000123456);
  EXPECT_EQ(stamp_to_us(-1500, StampUnit::nanoseconds), -2);  // floor
  EXPECT_EQ(stamp_to_us(12, StampUnit::seconds), 12000000);
  EXPECT_EQ(stamp_to_us(42, StampUnit::microseconds), 42);
}

TEST(DatasetLayoutParsers, SecondsParseExactlyToMicroseconds) {
  EXPECT_EQ(parse_seconds_to_us("1574859771.744660"), 1574859771744660);
  EXPECT_EQ(parse_seconds_to_us("12.5"), 12500000);
  EXPECT_EQ(parse_seconds_to_us("7"), 7000000);
  EXPECT_EQ(parse_seconds_to_us("1.12345678"), 1123456);  // truncated past µs
  EXPECT_FALSE(parse_seconds_to_us("-1.5"));
  EXPECT_FALSE(parse_seconds_to_us("1.5e3"));
  EXPECT_FALSE(parse_seconds_to_us(""));
  EXPECT_FALSE(parse_seconds_to_us("12.x"));
}

TEST(DatasetLayoutParsers, BoreasFolderNamesGiveTheirUtcTime) {
  EXPECT_EQ(boreas_folder_time("boreas-2021-09-21-00-00"), kBoreasUpgradeUnixTime);
  EXPECT_EQ(boreas_folder_time("boreas-2020-11-26-13-58"), 1606399080);
  EXPECT_FALSE(boreas_folder_time("boreas-2021-13-01-00-00"));
  EXPECT_FALSE(boreas_folder_time("boreas-objects-v1"));
  EXPECT_FALSE(boreas_folder_time("2021-09-21-00-00"));
}

// --- Rigid3 -----------------------------------------------------------------------

void expect_pose(const Pose2& got, const Pose2& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(wrap_angle(got.yaw - want.yaw), 0.0, tol);
}

TEST(Rigid3Test, ComposesAndInvertsLikePose2InThePlane) {
  const Pose2 a{1.0, -2.0, 0.3}, b{0.5, 4.0, -1.2};
  expect_pose(project_to_se2(lift_to_se3(a) * lift_to_se3(b)), a * b);
  expect_pose(project_to_se2(lift_to_se3(a).inverse()), a.inverse());
  expect_pose(project_to_se2(lift_to_se3(a) * lift_to_se3(a).inverse()), Pose2::identity());
}

TEST(Rigid3Test, BoreasRadarFrameIsZDownWithXAlongTheHeading) {
  // roll = pi: the radar's x axis points along the heading, y to the right, z down.
  const double heading = 0.7;
  const Rigid3 pose = from_boreas_pose(10, 20, 3, kPi, 0.0, heading);
  EXPECT_NEAR(pose.R[0], std::cos(heading), 1e-12);  // x axis, east component
  EXPECT_NEAR(pose.R[3], std::sin(heading), 1e-12);  //         north component
  EXPECT_NEAR(pose.R[1], std::sin(heading), 1e-12);  // y axis: to the right of the heading
  EXPECT_NEAR(pose.R[4], -std::cos(heading), 1e-12);
  EXPECT_NEAR(pose.R[8], -1.0, 1e-12);               // z axis down
  EXPECT_LT(orthonormality_error(from_boreas_pose(0, 0, 0, 0.1, -0.2, 2.5)), 1e-12);
  // Driving 2 m forward while turning left by 0.05 rad: in the z-down frame
  // the motion is +2 m in x and a negative (clockwise about z-down) yaw.
  const Rigid3 next = from_boreas_pose(10 + 2 * std::cos(heading), 20 + 2 * std::sin(heading), 3, kPi,
                                       0.0, heading + 0.05);
  expect_pose(project_to_se2(pose.inverse() * next), {2.0, 0.0, -0.05});
}

TEST(Rigid3Test, InterpolationIsGeodesic) {
  const Rigid3 a = lift_to_se3({0, 0, 0.2}, 1.0), b = lift_to_se3({4, -2, 1.0}, 3.0);
  const Rigid3 mid = interpolate(a, b, 0.25);
  expect_pose(project_to_se2(mid), {1.0, -0.5, 0.4});
  EXPECT_NEAR(mid.t[2], 1.5, 1e-12);
  expect_pose(project_to_se2(interpolate(a, b, 0.0)), project_to_se2(a));
  expect_pose(project_to_se2(interpolate(a, b, 1.0)), project_to_se2(b));
  // About a tilted axis too: the rotation angle grows linearly.
  const Rigid3 tilted = from_boreas_pose(0, 0, 0, 0.4, -0.3, 0.9);
  EXPECT_NEAR(rotation_angle(interpolate(Rigid3::identity(), tilted, 0.5)),
              0.5 * rotation_angle(tilted), 1e-12);
  // Close to a half turn the short way is still found.
  const Rigid3 half = lift_to_se3({0, 0, kPi - 1e-6});
  EXPECT_NEAR(rotation_angle(interpolate(Rigid3::identity(), half, 0.5)), (kPi - 1e-6) / 2, 1e-6);
}

}  // namespace
}  // namespace bfar::io
