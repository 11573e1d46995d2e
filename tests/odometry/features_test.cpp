// Detections to Cartesian points, with per-azimuth time offsets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/odometry/features.hpp"

namespace bfar::odometry {
namespace {

// 8 azimuths x 200 bins, fixed threshold 100: only the cells set below are detections.
FeatureSettings fixed_settings() {
  FeatureSettings c;
  c.detector = DetectorConfig{};
  c.detector.detector = DetectorKind::fixed;
  c.detector.offset = 100.0;
  c.min_range_m = 0.0;
  c.max_range_m = 1000.0;
  return c;
}

ScanU8 small_scan() {
  ScanU8 scan = ScanU8::zeros(8, 200, 0.05);
  for (std::size_t a = 0; a < 8; ++a) scan.timestamps_us[a] = 1000 + 100 * static_cast<std::int64_t>(a);
  scan.at(2, 40) = 200;   // azimuth 2: 90 deg, range 40.5 * 0.05 = 2.025 m
  scan.at(5, 100) = 150;  // azimuth 5: 225 deg, range 5.025 m
  scan.at(5, 150) = 120;  // same azimuth, 7.525 m
  return scan;
}

// Recorded Navtech stamps come in bursts (host arrival times); the fit
// replaces them by their line, the raw reading keeps them.
TEST(Features, BurstyAzimuthStampsAreFittedToTheirLine) {
  ScanU8 scan = small_scan();
  // True times 1000 + 100 a; arrivals in two bursts of four: +-150 us off.
  const std::int64_t jitter[8] = {150, 50, -50, -150, 150, 50, -50, -150};
  for (std::size_t a = 0; a < 8; ++a) scan.timestamps_us[a] += jitter[a];
  FeatureSettings config = fixed_settings();
  FrameFeatures fitted, raw;
  FeatureExtractor(config).extract(scan.view(), 1000, fitted);
  config.fit_azimuth_times = false;
  FeatureExtractor(config).extract(scan.view(), 1000, raw);
  // The least-squares line of the arrivals, x = a - 3.5: slope = sum x t / sum x^2.
  double sxt = 0.0, sxx = 0.0;
  for (int a = 0; a < 8; ++a) {
    sxt += (a - 3.5) * static_cast<double>(scan.timestamps_us[a]);
    sxx += (a - 3.5) * (a - 3.5);
  }
  const double slope = sxt / sxx;
  EXPECT_EQ(fitted.reference_us, 1350);  // the mean arrival is the true middle here
  for (std::size_t a = 0; a < 8; ++a)
    EXPECT_NEAR(fitted.azimuth_dt_s[a], slope * (static_cast<double>(a) - 3.5) * 1e-6, 1e-12) << a;
  EXPECT_NEAR(fitted.azimuth_dt_s[1] - fitted.azimuth_dt_s[0], slope * 1e-6, 1e-12);
  // Raw: the middle of the first and last arrival, offsets as recorded.
  EXPECT_EQ(raw.reference_us, (1150 + 1550) / 2);
  EXPECT_NEAR(raw.azimuth_dt_s[0], (1150.0 - 1350.0) * 1e-6, 1e-12);
  EXPECT_NEAR(raw.azimuth_dt_s[3], (1150.0 - 1350.0) * 1e-6, 1e-12);  // 1300 - 150
}

TEST(Features, PolarToCartesianWithTimeOffsets) {
  const ScanU8 scan = small_scan();
  FeatureExtractor extractor(fixed_settings());
  FrameFeatures f;
  extractor.extract(scan.view(), 1300, f);
  EXPECT_EQ(f.stamp_us, 1300);
  EXPECT_TRUE(f.timed);
  // Offsets from the sweep's middle (1000 + 1700) / 2, not from the stamp.
  EXPECT_EQ(f.reference_us, 1350);
  ASSERT_EQ(f.azimuth_dt_s.size(), 8u);
  EXPECT_NEAR(f.azimuth_dt_s[0], -350e-6, 1e-12);
  EXPECT_NEAR(f.azimuth_dt_s[7], 350e-6, 1e-12);
  ASSERT_EQ(f.points.size(), 3u);
  EXPECT_EQ(f.detections, 3u);
  EXPECT_NEAR(f.points[0].x, 0.0, 1e-12);
  EXPECT_NEAR(f.points[0].y, 2.025, 1e-12);
  EXPECT_EQ(f.points[0].intensity, 200.0f);
  EXPECT_EQ(f.points[0].azimuth, 2u);
  const double c = std::cos(1.25 * std::numbers::pi), s = std::sin(1.25 * std::numbers::pi);
  EXPECT_NEAR(f.points[1].x, 5.025 * c, 1e-12);
  EXPECT_NEAR(f.points[1].y, 5.025 * s, 1e-12);
  EXPECT_NEAR(f.points[2].x, 7.525 * c, 1e-12);
  EXPECT_GE(f.detect_ms, 0.0);
  EXPECT_GE(f.points_ms, 0.0);

  // Explicit angles are used as given; reverse_sweep mirrors them.
  ScanU8 turned = scan;
  for (std::size_t a = 0; a < 8; ++a) turned.angles_rad[a] = 0.1 * static_cast<double>(a);
  FeatureSettings reversed = fixed_settings();
  reversed.reverse_sweep = true;
  FeatureExtractor mirrored(reversed);
  mirrored.extract(turned.view(), 1300, f);
  ASSERT_EQ(f.points.size(), 3u);
  EXPECT_NEAR(f.points[0].x, 2.025 * std::cos(0.2), 1e-12);
  EXPECT_NEAR(f.points[0].y, -2.025 * std::sin(0.2), 1e-12);
}

TEST(Features, RangeGateInvalidAzimuthsAndUntimedScans) {
  ScanU8 scan = small_scan();
  FeatureSettings gated = fixed_settings();
  gated.min_range_m = 3.0;
  gated.max_range_m = 6.0;
  FeatureExtractor extractor(gated);
  FrameFeatures f;
  extractor.extract(scan.view(), 1300, f);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_NEAR(std::hypot(f.points[0].x, f.points[0].y), 5.025, 1e-12);

  scan.valid[5] = 0;
  FeatureExtractor all(fixed_settings());
  all.extract(scan.view(), 1300, f);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_EQ(f.points[0].azimuth, 2u);

  // Timestamps all zero ("unknown") or absent: untimed, offsets 0.
  for (auto& t : scan.timestamps_us) t = 0;
  all.extract(scan.view(), 1300, f);
  EXPECT_FALSE(f.timed);
  EXPECT_EQ(f.azimuth_dt_s.size(), 8u);
  EXPECT_EQ(f.azimuth_dt_s[3], 0.0);
  ScanViewU8 bare = scan.view();
  bare.timestamps_us = {};
  all.extract(bare, 1300, f);
  EXPECT_FALSE(f.timed);
}

TEST(Features, BadInputsAreInputErrors) {
  ScanU8 scan = small_scan();
  scan.timestamps_us[6] = 1000 + 2 * kMaxAzimuthOffsetUs;
  FeatureExtractor extractor(fixed_settings());
  FrameFeatures f;
  f.points.push_back({});
  try {
    extractor.extract(scan.view(), 1300, f);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("azimuth 6"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(f.points.empty());  // left cleared

  const ScanU8 other = ScanU8::zeros(4, 50);
  EXPECT_THROW(
      features_from_detections(other.view(), extractor.detections(), 0, fixed_settings(), f),
      InputError);
  // An inconsistent view (metadata of the wrong length) is the detector's InputError.
  ScanViewU8 broken = small_scan().view();
  const std::vector<double> three_angles(3, 0.0);
  broken.angles_rad = three_angles;
  EXPECT_THROW(extractor.extract(broken, 0, f), InputError);
}

TEST(Features, EveryBackendGivesTheSameFeatures) {
  const ScanU8 scan = small_scan();
  FrameFeatures reference, other;
  FeatureSettings scalar = fixed_settings();
  scalar.backend = "scalar";
  FeatureExtractor(scalar).extract(scan.view(), 1300, reference);
  FeatureExtractor(fixed_settings()).extract(scan.view(), 1300, other);
  ASSERT_EQ(reference.points.size(), other.points.size());
  for (std::size_t i = 0; i < other.points.size(); ++i) {
    EXPECT_EQ(reference.points[i].x, other.points[i].x);
    EXPECT_EQ(reference.points[i].y, other.points[i].y);
  }
  FeatureSettings unknown = fixed_settings();
  unknown.backend = "quantum";
  EXPECT_THROW(FeatureExtractor{unknown}, BackendError);
}

}  // namespace
}  // namespace bfar::odometry
