// Ground truth matched to scans by stamp (never by row order) and expressed
// as relative T_{i-1<-i} and absolute T_{ref<-i} poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/ground_truth.hpp"
#include "dataset_fixtures.hpp"
#include "io_test_support.hpp"

namespace bfar::io {
namespace {

using test::oxford_gt_row;
using test::oxford_motion;

void expect_pose(const std::optional<Pose2>& got, const Pose2& want, double tol = 1e-9) {
  ASSERT_TRUE(got.has_value());
  EXPECT_NEAR(got->x, want.x, tol);
  EXPECT_NEAR(got->y, want.y, tol);
  EXPECT_NEAR(wrap_angle(got->yaw - want.yaw), 0.0, tol);
}

bool has_problem(const GroundTruth& gt, std::initializer_list<std::string_view> words) {
  return std::any_of(gt.problems.begin(), gt.problems.end(), [&](const std::string& p) {
    return std::all_of(words.begin(), words.end(),
                       [&](std::string_view w) { return p.find(w) != std::string::npos; });
  });
}

class GroundTruthTest : public test::ScratchDirTest {};

TEST_F(GroundTruthTest, OxfordRowsMatchByRadarStampsInAnyOrder) {
  const auto stamps = test::stamps_every(1000000, 250000, 6);
  // Shuffled rows; pair 3 is written the other way round (source = earlier scan);
  // one row names a stamp that is no scan, one links two non-consecutive scans,
  // one repeats pair 2 with other values.
  std::string csv = test::kOxfordGtHeader;
  csv += oxford_gt_row(stamps[4], stamps[3], oxford_motion(4));
  csv += oxford_gt_row(stamps[1], stamps[0], oxford_motion(1));
  csv += oxford_gt_row(stamps[2], stamps[3], oxford_motion(3).inverse());
  csv += oxford_gt_row(stamps[2], stamps[1], oxford_motion(2));
  csv += oxford_gt_row(7777, stamps[1], {1, 1, 1});
  csv += oxford_gt_row(stamps[5], stamps[2], {9, 9, 0});
  csv += oxford_gt_row(stamps[2], stamps[1], {5, 5, 0.5});
  csv += oxford_gt_row(stamps[5], stamps[4], oxford_motion(5));
  test::write_text(file("radar_odometry.csv"), csv);

  const GroundTruth gt = read_oxford_odometry(file("radar_odometry.csv"), stamps);
  EXPECT_EQ(gt.rows, 8u);
  EXPECT_EQ(gt.pairs_matched, 5u);
  EXPECT_EQ(gt.rows_unmatched, 2u);
  EXPECT_FALSE(gt.relative[0]);
  for (std::size_t i = 1; i < 6; ++i) expect_pose(gt.relative[i], oxford_motion(i));
  // Absolute poses compose the chain: T_{0<-i} = T_{0<-1} ... T_{i-1<-i}.
  Pose2 chain = Pose2::identity();
  expect_pose(gt.absolute[0], chain);
  for (std::size_t i = 1; i < 6; ++i) {
    chain = chain * oxford_motion(i);
    expect_pose(gt.absolute[i], chain);
  }
  EXPECT_TRUE(has_problem(gt, {"2 rows match no consecutive scan pair", "line 6", "7777"}));
  EXPECT_TRUE(has_problem(gt, {"1 row repeats", "line 8"}));
}

TEST_F(GroundTruthTest, OxfordMissingPairsBreakTheAbsoluteChain) {
  const auto stamps = test::stamps_every(1000000, 250000, 5);
  std::string csv = test::kOxfordGtHeader;
  for (std::size_t i : {1, 2, 4}) csv += oxford_gt_row(stamps[i], stamps[i - 1], oxford_motion(i));
  test::write_text(file("gt.csv"), csv);
  const GroundTruth gt = read_oxford_odometry(file("gt.csv"), stamps);
  EXPECT_EQ(gt.pairs_matched, 3u);
  EXPECT_FALSE(gt.relative[3]);
  expect_pose(gt.relative[4], oxford_motion(4));
  EXPECT_TRUE(gt.absolute[2]);
  EXPECT_FALSE(gt.absolute[3]);
  EXPECT_FALSE(gt.absolute[4]);  // no guess across the break
  EXPECT_TRUE(has_problem(gt, {"1 consecutive scan pair has no ground truth", "scans 2 -> 3"}));
}

TEST_F(GroundTruthTest, OxfordGroundTruthMatchingNothingIsAProblemNotAnError) {
  const auto stamps = test::stamps_every(1000000, 250000, 3);
  std::string csv = test::kOxfordGtHeader;
  csv += oxford_gt_row(5, 4, {2, 0, 0});
  csv += oxford_gt_row(9, 8, {2, 0, 0});
  test::write_text(file("gt.csv"), csv);
  const GroundTruth gt = read_oxford_odometry(file("gt.csv"), stamps);
  EXPECT_EQ(gt.pairs_matched, 0u);
  EXPECT_EQ(gt.rows_unmatched, 2u);
  EXPECT_TRUE(has_problem(gt, {"ground truth matches no scan pair", "2 rows read"}));
}

TEST_F(GroundTruthTest, OxfordMalformedFilesNameTheLine) {
  const auto stamps = test::stamps_every(1000000, 250000, 3);
  test::write_text(file("nohdr.csv"), "a,b,c\n1,2,3\n");
  test::expect_io_error([&] { read_oxford_odometry(file("nohdr.csv"), stamps); }, file("nohdr.csv"),
                        {"line 1", "no column 'x'"});
  std::string csv = std::string(test::kOxfordGtHeader) + oxford_gt_row(stamps[1], stamps[0], {2, 0, 0});
  csv += "1,2,abc,0,0,0,0,0,1250000,1000000\n";
  test::write_text(file("bad.csv"), csv);
  test::expect_io_error([&] { read_oxford_odometry(file("bad.csv"), stamps); }, file("bad.csv"),
                        {"line 3", "x 'abc' is not a finite number"});
  // Two signs are not a number ("+-2" was read as -2).
  csv = std::string(test::kOxfordGtHeader) + "1,2,+-2,0,0,0,0,0,1250000,1000000\n";
  test::write_text(file("signs.csv"), csv);
  test::expect_io_error([&] { read_oxford_odometry(file("signs.csv"), stamps); }, file("signs.csv"),
                        {"line 2", "x '+-2' is not a finite number"});
  test::write_text(file("short.csv"), std::string(test::kOxfordGtHeader) + "1,2,3\n");
  test::expect_io_error([&] { read_oxford_odometry(file("short.csv"), stamps); }, file("short.csv"),
                        {"line 2", "has 3 fields"});
  test::expect_io_error([&] { read_oxford_odometry(file("none.csv"), stamps); }, file("none.csv"),
                        {"does not exist"});
}

TEST_F(GroundTruthTest, BoreasEnuPosesBecomeRadarFrameMotion) {
  const auto stamps = test::stamps_every(1630597331060160, 250000, 5);
  const auto trajectory = test::boreas_trajectory(5);
  std::string csv = test::kBoreasHeader;
  for (std::size_t i : {3, 0, 1, 2, 4}) csv += test::boreas_row(stamps[i], trajectory[i]);  // unsorted
  csv += test::boreas_row(stamps[4] + 1, trajectory[4]);  // matches no scan
  test::write_text(file("radar_poses.csv"), csv);
  const GroundTruth gt = read_boreas_poses(file("radar_poses.csv"), stamps);
  EXPECT_EQ(gt.rows, 6u);
  EXPECT_EQ(gt.rows_unmatched, 1u);
  EXPECT_EQ(gt.pairs_matched, 4u);
  // 2 m forward and a 0.05 rad left turn per scan: in the z-down radar frame
  // that is x = +2 and yaw = -0.05.
  for (std::size_t i = 1; i < 5; ++i) expect_pose(gt.relative[i], {2.0, 0.0, -0.05}, 1e-6);
  expect_pose(gt.absolute[0], Pose2::identity());
  expect_pose(gt.absolute[2], Pose2{2.0, 0.0, -0.05} * Pose2{2.0, 0.0, -0.05}, 1e-6);
  EXPECT_TRUE(has_problem(gt, {"non-monotonic", "line 3"}));
  EXPECT_TRUE(has_problem(gt, {"1 row matches no scan", "line 7"}));
}

TEST_F(GroundTruthTest, BoreasWithoutHeaderAndWithMissingScansPoses) {
  const auto stamps = test::stamps_every(1630597331060160, 250000, 4);
  const auto trajectory = test::boreas_trajectory(4);
  std::string csv;
  for (std::size_t i : {0, 1, 3}) csv += test::boreas_row(stamps[i], trajectory[i]);
  test::write_text(file("p.csv"), csv);
  const GroundTruth gt = read_boreas_poses(file("p.csv"), stamps);
  EXPECT_EQ(gt.pairs_matched, 1u);
  EXPECT_FALSE(gt.relative[3]);
  expect_pose(gt.absolute[3], Pose2{2.0, 0.0, -0.05} * Pose2{2.0, 0.0, -0.05} * Pose2{2.0, 0.0, -0.05},
              1e-6);  // absolute poses need no chain
  EXPECT_TRUE(has_problem(gt, {"1 scan has no ground-truth pose", "scan 2"}));
}

TEST_F(GroundTruthTest, MulranPosesAreInterpolatedAndMovedIntoTheRadarFrame) {
  const auto stamps_ns = test::write_mulran_folder(dir_, 5);  // gt at 10 Hz, scans between rows
  std::vector<std::int64_t> stamps;
  for (const auto ns : stamps_ns) stamps.push_back(ns / 1000);
  const Pose2 ext = mulran_preset().sensor_in_vehicle;
  const GroundTruth gt = read_mulran_poses(dir_ / "global_pose.csv", stamps, ext, 200000);
  EXPECT_EQ(gt.pairs_matched, 4u);
  EXPECT_TRUE(gt.problems.empty());
  // The scan times (µs, as the sequence has them) on the fixture's clock.
  const auto t = [&](std::size_t i) { return static_cast<double>(stamps[i] - 1566535000000000) / 1e6; };
  for (std::size_t i = 1; i < 5; ++i) {
    const Pose2 want = (test::mulran_base_pose(t(i - 1)) * ext).inverse() * (test::mulran_base_pose(t(i)) * ext);
    expect_pose(gt.relative[i], want, 1e-6);
  }
  // Without the extrinsic, the base frame's own motion.
  const GroundTruth base = read_mulran_poses(dir_ / "global_pose.csv", stamps, Pose2::identity(), 200000);
  expect_pose(base.relative[2], between(test::mulran_base_pose(t(1)), test::mulran_base_pose(t(2))), 1e-6);
  expect_pose(base.absolute[4], between(test::mulran_base_pose(t(0)), test::mulran_base_pose(t(4))), 1e-6);
  // A tolerance below the gt spacing leaves scans between rows unmatched.
  const GroundTruth tight = read_mulran_poses(dir_ / "global_pose.csv", stamps, ext, 10000);
  EXPECT_EQ(tight.pairs_matched, 0u);
  EXPECT_TRUE(has_problem(tight, {"ground truth matches no scan pair"}));
}

TEST_F(GroundTruthTest, MulranScansOutsideTheGroundTruthSpanAreReported) {
  const auto stamps_ns = test::write_mulran_folder(dir_, 3);
  std::vector<std::int64_t> stamps;
  for (const auto ns : stamps_ns) stamps.push_back(ns / 1000);
  stamps.push_back(stamps.back() + 10000000);  // 10 s past the last pose
  const GroundTruth gt = read_mulran_poses(dir_ / "global_pose.csv", stamps, Pose2::identity(), 200000);
  EXPECT_EQ(gt.pairs_matched, 2u);
  EXPECT_FALSE(gt.absolute[3]);
  EXPECT_TRUE(has_problem(gt, {"1 scan has no ground-truth pose", "scan 3", "time span"}));
  test::write_text(file("bad.csv"), "1566535000000000000,1,0,0,0,0,1,0,0,0,0,1\n");
  test::expect_io_error([&] { read_mulran_poses(file("bad.csv"), stamps, {}, 1); }, file("bad.csv"),
                        {"line 1", "12 fields, expected 13"});
  test::write_text(file("skew.csv"), "1566535000000000000,2,0,0,0,0,1,0,0,0,0,1,0\n");
  test::expect_io_error([&] { read_mulran_poses(file("skew.csv"), stamps, {}, 1); }, file("skew.csv"),
                        {"line 1", "not a rotation"});
}

}  // namespace
}  // namespace bfar::io
