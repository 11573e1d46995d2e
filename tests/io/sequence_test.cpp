// The Sequence: one folder per dataset in its real layout, access by index
// and by time, lazy decoding, ground truth, and bad input reported clearly.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <string>
#include <iostream>
#include <numbers>

#include "bfar/io/sequence.hpp"
#include "dataset_fixtures.hpp"
#include "io_test_support.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;
using test::pixel;

bool has_problem(const Sequence& s, std::initializer_list<std::string_view> words) {
  return std::any_of(s.problems().begin(), s.problems().end(), [&](const std::string& p) {
    return std::all_of(words.begin(), words.end(),
                       [&](std::string_view w) { return p.find(w) != std::string::npos; });
  });
}

std::string joined(const Sequence& s) {
  std::string out;
  for (const auto& p : s.problems()) out += p + "\n";
  return out;
}

class SequenceTest : public test::ScratchDirTest {};

TEST_F(SequenceTest, OxfordSequenceByIndexAndTimeWithRelativeGroundTruth) {
  const auto stamps = test::write_oxford_folder(dir_, 5, 6, 40);
  const Sequence seq = Sequence::open(dir_);
  EXPECT_EQ(seq.format(), DatasetFormat::oxford);
  EXPECT_EQ(seq.preset().name, "oxford");
  ASSERT_EQ(seq.size(), 5u);
  EXPECT_TRUE(seq.problems().empty()) << joined(seq);
  EXPECT_EQ(seq.stamp_us(3), stamps[3]);
  EXPECT_DOUBLE_EQ(seq.duration_s(), 1.0);
  EXPECT_EQ(seq.find(stamps[2]), 2u);
  EXPECT_FALSE(seq.find(stamps[2] + 1));
  EXPECT_EQ(seq.nearest(stamps[2] + 124999), 2u);
  EXPECT_EQ(seq.nearest(stamps[2] + 125000), 2u);  // a tie goes to the earlier scan
  EXPECT_EQ(seq.nearest(stamps[2] + 125001), 3u);
  EXPECT_EQ(seq.nearest(0), 0u);
  EXPECT_EQ(seq.nearest(stamps[4] + 99999999), 4u);

  const SequenceScan s = seq.read(3);
  EXPECT_EQ(s.index, 3u);
  EXPECT_EQ(s.stamp_us, stamps[3]);
  EXPECT_EQ(s.path, dir_ / "radar" / (std::to_string(stamps[3]) + ".png"));
  EXPECT_EQ(test::cell(s.scan, 5, 39), pixel(5, 39, 3));
  EXPECT_EQ(s.scan.resolution_m, 0.0438);
  EXPECT_EQ(s.scan.timestamps_us[1], stamps[3] + 625);

  EXPECT_TRUE(seq.has_ground_truth());
  EXPECT_EQ(seq.gt_pairs_matched(), 4u);
  EXPECT_FALSE(seq.relative_pose(0));
  ASSERT_TRUE(seq.relative_pose(2));
  EXPECT_NEAR(seq.relative_pose(2)->x, test::oxford_motion(2).x, 1e-12);
  EXPECT_NEAR(seq.relative_pose(2)->yaw, test::oxford_motion(2).yaw, 1e-12);
  ASSERT_TRUE(seq.absolute_pose(2));
  const Pose2 two = test::oxford_motion(1) * test::oxford_motion(2);
  EXPECT_NEAR(seq.absolute_pose(2)->y, two.y, 1e-12);

  EXPECT_THROW(seq.read(5), InputError);
  EXPECT_THROW(seq.relative_pose(9), InputError);
}

TEST_F(SequenceTest, OptionsOverrideThePresetAndSkipTheGroundTruth) {
  test::write_oxford_folder(dir_, 3);
  SequenceOptions options;
  options.resolution_m = 0.0432;  // the Oxford SDK's value
  options.range_offset_m = 0.1;
  options.load_ground_truth = false;
  const Sequence seq = Sequence::open(dir_ / "radar", options);
  EXPECT_EQ(seq.root(), dir_);
  EXPECT_EQ(seq.read(0).scan.resolution_m, 0.0432);
  EXPECT_EQ(seq.read(0).scan.range_offset_m, 0.1);
  EXPECT_FALSE(seq.has_ground_truth());
  EXPECT_EQ(seq.gt_pairs_matched(), 0u);
  options.resolution_m = -1.0;
  EXPECT_THROW(Sequence::open(dir_, options), ConfigError);
}

TEST_F(SequenceTest, GapsMissingGroundTruthAndUnmatchedRowsAreProblems) {
  const auto stamps = test::write_oxford_folder(dir_, 6);
  // Scan 4 is gone from the folder and the index: a 0.5 s step among 0.25 s ones.
  std::filesystem::remove(dir_ / "radar" / (std::to_string(stamps[4]) + ".png"));
  std::string index;
  for (std::size_t i : {0, 1, 2, 3, 5}) index += std::to_string(stamps[i]) + " 1\n";
  test::write_text(dir_ / "radar.timestamps", index);
  const Sequence seq = Sequence::open(dir_);
  ASSERT_EQ(seq.size(), 5u);
  EXPECT_TRUE(has_problem(seq, {"gap: 0.5 s between scans 3 and 4", "median step 0.25 s"})) << joined(seq);
  // The rows of pairs (3,4) and (4,5) now name a stamp that is no scan.
  EXPECT_TRUE(has_problem(seq, {"2 rows match no consecutive scan pair"})) << joined(seq);
  EXPECT_TRUE(has_problem(seq, {"1 consecutive scan pair has no ground truth", "scans 3 -> 4"}));
  EXPECT_EQ(seq.gt_pairs_matched(), 3u);

  std::filesystem::remove(dir_ / "gt" / "radar_odometry.csv");
  const Sequence without = Sequence::open(dir_);
  EXPECT_FALSE(without.has_ground_truth());
  EXPECT_TRUE(has_problem(without, {"no ground truth", "gt/radar_odometry.csv does not exist"}));
}

TEST_F(SequenceTest, EmptyAndUnknownFoldersFailNamingThem) {
  std::filesystem::create_directories(dir_ / "seq" / "radar");
  test::expect_io_error([&] { Sequence::open(dir_ / "seq"); }, dir_ / "seq", {"no scans", "radar/"});
  test::write_text(dir_ / "seq" / "radar.timestamps", "1547131046353776 1\n");
  test::expect_io_error([&] { Sequence::open(dir_ / "seq"); }, dir_ / "seq",
                        {"no scans", "radar.timestamps lists 1 scan with no file"});
}

TEST_F(SequenceTest, BoreasPresetFollowsTheFolderDateAndGroundTruthIsRadarFrame) {
  const fs::path before = dir_ / "boreas-2021-09-02-11-42";
  test::write_boreas_folder(before, 1630597331060160, 4);
  const Sequence seq = Sequence::open(before);
  EXPECT_EQ(seq.format(), DatasetFormat::boreas);
  EXPECT_EQ(seq.preset().name, "boreas-cir204");
  EXPECT_EQ(seq.read(1).scan.resolution_m, 0.0596);
  EXPECT_EQ(seq.gt_pairs_matched(), 3u);
  ASSERT_TRUE(seq.relative_pose(3));
  EXPECT_NEAR(seq.relative_pose(3)->x, 2.0, 1e-6);
  EXPECT_NEAR(seq.relative_pose(3)->yaw, -0.05, 1e-9);

  // After the upgrade; detected by applanix/ even without the boreas-* name.
  const fs::path after = dir_ / "after";
  test::write_boreas_folder(after, 1635953471000000, 3);
  const Sequence later = Sequence::open(after);
  EXPECT_EQ(later.format(), DatasetFormat::boreas);
  EXPECT_EQ(later.preset().resolution_m, 0.04381);
}

TEST_F(SequenceTest, BoreasRoadTripScansAreRecognisedByTheirBinCount) {
  const fs::path root = dir_ / "boreas-2024-12-03-13-15";
  const auto stamps = test::stamps_every(1733249256926350, 250000, 2);
  for (std::size_t i = 0; i < 2; ++i)
    test::write_navtech_png(root / "radar" / (std::to_string(stamps[i]) + ".png"), 3, kBoreasRtBins,
                            stamps[i], i);
  const Sequence seq = Sequence::open(root);
  EXPECT_EQ(seq.preset().name, "boreas-rt");
  EXPECT_TRUE(seq.problems().size() == 1 && has_problem(seq, {"no ground truth"})) << joined(seq);
  const SequenceScan s = seq.read(1);
  EXPECT_EQ(s.scan.bins, kBoreasRtBins);
  EXPECT_EQ(s.scan.range_offset_m, -0.31);
  EXPECT_EQ(s.chirp, (std::vector<std::uint8_t>{255, 255, 255}));  // the byte as stored
}

TEST_F(SequenceTest, MulranSequenceHasNanosecondStampsNegatedAnglesAndInterpolatedPoses) {
  const auto stamps_ns = test::write_mulran_folder(dir_ / "DCC01", 4);
  const Sequence seq = Sequence::open(dir_ / "DCC01");
  EXPECT_EQ(seq.format(), DatasetFormat::mulran);
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_EQ(seq.stamp_us(2), stamps_ns[2] / 1000);
  const SequenceScan s = seq.read(2);
  EXPECT_EQ(s.scan.azimuths, 400u);
  EXPECT_EQ(s.scan.bins, 30u);
  EXPECT_EQ(test::cell(s.scan, 10, 20), pixel(10, 20, 2));
  EXPECT_NEAR(s.scan.angles_rad[100], 1.5 * std::numbers::pi, 1e-12);
  EXPECT_EQ(s.scan.timestamps_us[200], seq.stamp_us(2) - 125000);  // stamp = end of sweep
  EXPECT_EQ(seq.gt_pairs_matched(), 3u) << joined(seq);
  ASSERT_TRUE(seq.absolute_pose(0));
  EXPECT_NEAR(seq.absolute_pose(0)->x, 0.0, 1e-9);
  // 8 m/s for ~0.25 s: about 2 m of forward motion per scan in the radar frame.
  ASSERT_TRUE(seq.relative_pose(1));
  EXPECT_NEAR(std::hypot(seq.relative_pose(1)->x, seq.relative_pose(1)->y), 2.0, 0.2);
}

TEST_F(SequenceTest, RadiateSequenceHasSecondStampsAndNoGroundTruth) {
  const auto stamps = test::write_radiate_folder(dir_ / "junction_1_0", 3);
  const Sequence seq = Sequence::open(dir_ / "junction_1_0" / "Navtech_Polar");
  EXPECT_EQ(seq.format(), DatasetFormat::radiate);
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_EQ(seq.stamp_us(1), stamps[1]);
  EXPECT_FALSE(seq.has_ground_truth());
  EXPECT_TRUE(seq.problems().empty()) << joined(seq);
  const SequenceScan s = seq.read(2);
  EXPECT_EQ(s.scan.bins, 24u);
  EXPECT_EQ(s.scan.resolution_m, 0.173611);
  EXPECT_EQ(test::cell(s.scan, 399, 23), pixel(399, 23, 2));
}

// This process's read(2) count and bytes read so far (/proc/self/io).
struct ReadCounters {
  long long syscr = -1, rchar = -1;
};
ReadCounters read_counters() {
  ReadCounters c;
  std::ifstream io("/proc/self/io");
  for (std::string key; io >> key;) {
    long long value = 0;
    io >> value;
    if (key == "syscr:") c.syscr = value;
    if (key == "rchar:") c.rchar = value;
  }
  return c;
}

TEST_F(SequenceTest, OpeningNineThousandScansDecodesNothing) {
  // 9000 empty "PNG" files: any decoding would fail. The index and a full
  // ground-truth CSV must still be read, each once: counted in read(2) calls
  // and bytes, not timed (a shared CI machine makes timings noisy).
  constexpr std::size_t kScans = 9000;
  const auto stamps = test::stamps_every(1547131046353776, 250000, kScans);
  std::string index, gt = test::kOxfordGtHeader;
  std::filesystem::create_directories(dir_ / "radar");
  for (std::size_t i = 0; i < kScans; ++i) {
    std::ofstream(dir_ / "radar" / (std::to_string(stamps[i]) + ".png"));
    index += std::to_string(stamps[i]) + " 1\n";
    if (i > 0) gt += test::oxford_gt_row(stamps[i], stamps[i - 1], test::oxford_motion(i));
  }
  test::write_text(dir_ / "radar.timestamps", index);
  test::write_text(dir_ / "gt" / "radar_odometry.csv", gt);
  const ReadCounters before = read_counters();
  if (before.syscr < 0) GTEST_SKIP() << "no /proc/self/io: read counts unavailable";
  const auto start = std::chrono::steady_clock::now();
  const Sequence seq = Sequence::open(dir_);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const ReadCounters after = read_counters();
  const auto files = static_cast<long long>(index.size() + gt.size());
  std::cout << "[ measured ] opening " << kScans << " scans with ground truth: " << ms << " ms, "
            << after.syscr - before.syscr << " reads, " << after.rchar - before.rchar
            << " bytes (index + ground truth: " << files << ")\n";
  EXPECT_EQ(seq.size(), kScans);
  EXPECT_EQ(seq.gt_pairs_matched(), kScans - 1);
  EXPECT_TRUE(seq.absolute_pose(kScans - 1));
  // Each file read once (plus the counters' own small reads), and no read
  // per scan file: one per scan would add 9000 calls.
  EXPECT_LE(after.rchar - before.rchar, files + files / 10 + 65536);
  EXPECT_LE(after.syscr - before.syscr, files / 1024 + 500);
  test::expect_io_error([&] { seq.read(17); }, seq.path(17), {"file is empty"});
}

}  // namespace
}  // namespace bfar::io
