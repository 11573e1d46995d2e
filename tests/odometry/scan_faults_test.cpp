// Odometry that never lies (issue #16 item 4): each scan fault of
// odometry/scan_faults.hpp is found on its own and a clean scan has none;
// then a long rendered drive with random faulty scans (all-zero, saturated,
// half-invalid, duplicated, shuffled azimuths) where no NaN or Inf leaves the
// pipeline, every injected fault is flagged (and nothing else is), a flagged
// scan's pose is the prediction, and the next scans register on the truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include "bfar/odometry/odometry.hpp"
#include "bfar/odometry/scan_faults.hpp"
#include "synthetic_radar.hpp"
#include "../test_units.hpp"

namespace bfar::odometry {
namespace {

using bfar::test::kDegPerRad;

enum class Fault { zero, saturated, half_invalid, duplicate, shuffled };

ScanFaults expected_of(Fault f) {
  ScanFaults e;
  e.blank = f == Fault::zero;
  e.saturated = f == Fault::saturated;
  e.invalid_azimuths = f == Fault::half_invalid;
  e.duplicate = f == Fault::duplicate;
  e.azimuth_order = f == Fault::shuffled;
  return e;
}

// `scan` damaged by `f`; `previous` is the scan fed before it (duplicate).
ScanU8 inject(Fault f, const ScanU8& scan, const ScanU8& previous, std::mt19937& rng) {
  ScanU8 out = scan;
  switch (f) {
    case Fault::zero:
      std::fill(out.data.begin(), out.data.end(), std::uint8_t{0});
      break;
    case Fault::saturated: {  // the receiver clipped: half the cells at full scale
      std::bernoulli_distribution clipped(0.5);
      for (auto& v : out.data)
        if (clipped(rng)) v = 255;
      break;
    }
    case Fault::half_invalid: {  // one half of the turn lost
      const std::size_t start = std::uniform_int_distribution<std::size_t>(0, 199)(rng);
      for (std::size_t a = start; a < start + 200; ++a) out.valid[a] = 0;
      break;
    }
    case Fault::duplicate:  // the previous sweep's cells stored again under this scan's stamps
      out.data = previous.data;
      break;
    case Fault::shuffled: {  // azimuth packets out of order, each with its angle and stamp
      std::vector<std::size_t> order(scan.azimuths);
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      for (std::size_t a = 0; a < scan.azimuths; ++a) {
        std::copy_n(scan.data.begin() + static_cast<std::ptrdiff_t>(order[a] * scan.bins),
                    scan.bins, out.row(a));
        out.angles_rad[a] = scan.angles_rad[order[a]];
        out.timestamps_us[a] = scan.timestamps_us[order[a]];
        out.valid[a] = scan.valid[order[a]];
      }
      break;
    }
  }
  return out;
}

bool finite(const io::Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}
bool finite(const Twist2& v) {
  return std::isfinite(v.vx) && std::isfinite(v.vy) && std::isfinite(v.omega);
}

test::RadarModel model() {
  test::RadarModel m;
  m.bins = 1500;  // 66 m, as odometry_test.cpp's street
  return m;
}

TEST(ScanFaults, EachFaultIsFoundAloneAndACleanScanHasNone) {
  const test::World world = test::make_street(120.0, 5);
  const test::Trajectory drive{{{30.0, 8.0, 0.05}}};
  std::mt19937 rng(5);
  const ScanU8 clean = test::render(world, drive, 0.0, model(), rng);
  std::uint64_t clean_hash = 0, hash = 0;
  EXPECT_EQ(find_scan_faults(clean.view(), clean_hash), ScanFaults{});
  for (const Fault f : {Fault::zero, Fault::saturated, Fault::half_invalid, Fault::shuffled}) {
    const ScanU8 bad = inject(f, clean, clean, rng);
    const ScanFaults found = find_scan_faults(bad.view(), hash);
    EXPECT_EQ(found, expected_of(f)) << static_cast<int>(f) << ": " << found.names();
  }
  // The hash tells cells apart (one cell changed) and ignores the stamps.
  ScanU8 moved = clean;
  for (auto& t : moved.timestamps_us) t += 250000;
  EXPECT_EQ(find_scan_faults(moved.view(), hash), ScanFaults{});
  EXPECT_EQ(hash, clean_hash);
  moved.data[12345] ^= 1;
  find_scan_faults(moved.view(), hash);
  EXPECT_NE(hash, clean_hash);
  // Any constant is blank, not only zero; a float scan is never "saturated".
  ScanF32 flat = ScanF32::zeros(400, 100);
  std::fill(flat.data.begin(), flat.data.end(), 255.0f);
  EXPECT_EQ(find_scan_faults(flat.view(), hash).names(), "blank");
  // One cell off the constant, in the last row, is not blank.
  ScanU8 almost = ScanU8::zeros(400, 100);
  almost.data.back() = 7;
  EXPECT_EQ(find_scan_faults(almost.view(), hash), ScanFaults{});
  // Full-scale cells are counted exactly at the threshold (a quarter of the
  // cells), wherever in their rows they lie.
  ScanU8 clipped = ScanU8::zeros(400, 100);
  for (std::size_t i = 0; i < clipped.data.size() / 4; ++i) clipped.data[4 * i + i % 4] = 255;
  EXPECT_EQ(find_scan_faults(clipped.view(), hash).names(), "saturated");
  clipped.data[4 * 777 + 777 % 4] = 254;
  EXPECT_EQ(find_scan_faults(clipped.view(), hash), ScanFaults{});
  // Angles sweeping the other way (a reversed preset) are in order.
  ScanU8 reversed = clean;
  for (auto& a : reversed.angles_rad) a = -a;
  EXPECT_FALSE(find_scan_faults(reversed.view(), hash).azimuth_order);
  // Stamps that go back are out of order even when the angles are not.
  ScanU8 late = clean;
  std::reverse(late.timestamps_us.begin(), late.timestamps_us.end());
  EXPECT_TRUE(find_scan_faults(late.view(), hash).azimuth_order);
}

TEST(ScanFaults, ALongDriveWithRandomFaultsNeverLiesAndRecovers) {
  constexpr std::size_t kScans = 72;  // 18 s, 144 m
  const test::RadarModel m = model();
  const test::World world = test::make_street(260.0, 1);
  const test::Trajectory drive{{{2.5, 8.0, 0.0}, {2.0, 8.0, 0.15}, {2.0, 8.0, -0.15},
                                {30.0, 8.0, 0.0}}};
  std::mt19937 rng(2024);
  // Faults 4-7 scans apart, each kind twice or more, in random order.
  std::vector<Fault> kinds;
  for (int r = 0; r < 3; ++r)
    for (const Fault f : {Fault::zero, Fault::saturated, Fault::half_invalid, Fault::duplicate,
                          Fault::shuffled})
      kinds.push_back(f);
  std::shuffle(kinds.begin(), kinds.end(), rng);
  std::vector<std::optional<Fault>> fault(kScans);
  std::size_t next = 4, k = 0;
  while (next < kScans - 3 && k < kinds.size()) {
    fault[next] = kinds[k++];
    next += std::uniform_int_distribution<std::size_t>(4, 7)(rng);
  }
  ASSERT_GE(k, 10u);

  Odometry odometry(preset("cfear3"));
  const io::Pose2 origin = drive.pose(0.5 * m.period_s).inverse();
  std::vector<io::Pose2> truth;
  std::vector<OdometryStep> steps;
  ScanU8 previous;
  for (std::size_t i = 0; i < kScans; ++i) {
    const double t0 = m.period_s * static_cast<double>(i);
    ScanU8 scan = test::render(world, drive, t0, m, rng);
    truth.push_back(origin * drive.pose(t0 + 0.5 * m.period_s));
    if (fault[i]) scan = inject(*fault[i], scan, previous, rng);
    const auto stamp = static_cast<std::int64_t>(std::llround((t0 + 0.5 * m.period_s) * 1e6));
    steps.push_back(odometry.process(scan.view(), stamp));
    previous = std::move(scan);
  }

  std::size_t flagged = 0;
  double worst_m = 0.0, worst_deg = 0.0;
  for (std::size_t i = 0; i < kScans; ++i) {
    const OdometryStep& s = steps[i];
    // Nothing non-finite leaves the library, whatever the scan.
    EXPECT_TRUE(finite(s.pose) && finite(s.relative) && finite(s.velocity)) << i;
    EXPECT_TRUE(finite(s.registration.pose)) << i;
    EXPECT_TRUE(std::isfinite(s.registration.initial_cost) &&
                std::isfinite(s.registration.final_cost))
        << i;
    // Flagged exactly where a fault was injected, with that fault.
    const ScanFaults want = fault[i] ? expected_of(*fault[i]) : ScanFaults{};
    EXPECT_EQ(s.faults, want) << "scan " << i << ": found '" << s.faults.names() << "'";
    if (!fault[i]) continue;
    ++flagged;
    // Not used: the prediction, the velocity kept, no keyframe.
    EXPECT_TRUE(s.degenerate) << i;
    EXPECT_FALSE(s.keyframe) << i;
    const double dt = static_cast<double>(s.reference_us - steps[i - 1].reference_us) * 1e-6;
    const io::Pose2 predicted = steps[i - 1].pose * exp_twist(steps[i - 1].velocity, dt);
    EXPECT_NEAR(s.pose.x, predicted.x, 1e-9) << i;
    EXPECT_NEAR(s.pose.y, predicted.y, 1e-9) << i;
    EXPECT_EQ(s.velocity.vx, steps[i - 1].velocity.vx) << i;
    // Recovered within two scans: registered, and the motion across the
    // fault (from the scan before it to two after, 6 m) is the true one
    // (bounds ~2x the worst seen; clean steps err up to 0.37 m, 0.4 deg).
    EXPECT_FALSE(steps[i + 1].degenerate) << i + 1;
    EXPECT_FALSE(steps[i + 2].degenerate) << i + 2;
    const io::Pose2 est = io::between(steps[i - 1].pose, steps[i + 2].pose);
    const io::Pose2 tru = io::between(truth[i - 1], truth[i + 2]);
    const io::Pose2 miss = io::between(tru, est);
    worst_m = std::max(worst_m, miss.translation_norm());
    worst_deg = std::max(worst_deg, std::abs(miss.yaw) * kDegPerRad);
    EXPECT_LT(miss.translation_norm(), 0.7) << "across the fault at " << i;
    EXPECT_LT(std::abs(miss.yaw) * kDegPerRad, 1.0) << "across the fault at " << i;
  }
  EXPECT_EQ(flagged, k);

  // And the whole drive stays on the truth (bounds ~2x what cfear3 gives).
  const io::Pose2 end_error = io::between(truth.back(), steps.back().pose);
  std::printf("%zu faults in %zu scans: worst miss across a fault %.3f m %.3f deg; end %.3f m "
              "%.3f deg over %.0f m\n",
              k, kScans, worst_m, worst_deg, end_error.translation_norm(),
              end_error.yaw * kDegPerRad, 8.0 * 0.25 * static_cast<double>(kScans));
  EXPECT_LT(end_error.translation_norm(), 3.0);
  EXPECT_LT(std::abs(end_error.yaw) * kDegPerRad, 2.0);
}

}  // namespace
}  // namespace bfar::odometry
