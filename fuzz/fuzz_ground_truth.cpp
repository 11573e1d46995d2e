// Ground-truth CSVs (io/ground_truth.hpp): the first byte picks Oxford's
// radar_odometry.csv, Boreas' radar_poses.csv or MulRan's global_pose.csv;
// the rest is the file. The scans' stamps are those of the seed corpus
// (make_seeds.cpp), so mutated rows still match scans.
#include "bfar/io/ground_truth.hpp"

#include <array>
#include <cmath>

#include "fuzz_support.hpp"

namespace {

constexpr std::array<std::int64_t, 4> kStamps = {1000000, 1250000, 1500000, 1750000};

bool finite(const bfar::io::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

void check(const bfar::io::GroundTruth& gt) {
  using bfar::fuzz::require;
  require(gt.relative.size() == kStamps.size() && gt.absolute.size() == kStamps.size(),
          "not one pose slot per scan");
  require(!gt.relative[0], "the first scan has a relative pose");
  for (const auto& pose : gt.relative) require(!pose || finite(*pose), "a non-finite relative pose");
  for (const auto& pose : gt.absolute) require(!pose || finite(*pose), "a non-finite absolute pose");
  require(gt.pairs_matched < kStamps.size(), "more pairs matched than there are");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bfar::fuzz::Selected input = bfar::fuzz::select(data, size);
  const std::string_view text = bfar::fuzz::as_text(input.bytes);
  bfar::fuzz::expect_only_documented_errors([&] {
    switch (input.selector % 3) {
      case 0:
        check(bfar::io::parse_oxford_odometry(text, "radar_odometry.csv", kStamps));
        break;
      case 1:
        check(bfar::io::parse_boreas_poses(text, "radar_poses.csv", kStamps));
        break;
      default:
        check(bfar::io::parse_mulran_poses(text, "global_pose.csv", kStamps,
                                           bfar::io::Pose2{1.5, -0.04, 0.9 * (input.selector & 1)},
                                           (input.selector >> 2) * 10000));
        break;
    }
  });
  return 0;
}
