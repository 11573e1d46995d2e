// Estimator semantics on hand-made windows, for uint8 and float32 scans.
#include <gtest/gtest.h>

#include <cmath>

#include "bfar/detector/detector.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"
#include "test_scans.hpp"

namespace bfar {
namespace {

template <class T>
class EstimatorTest : public ::testing::Test {};
using ScanTypes = ::testing::Types<std::uint8_t, float>;
TYPED_TEST_SUITE(EstimatorTest, ScanTypes);

// Row 1..10; train 2, guard 1. For the CUT at bin 5 the training cells are
// bins 2, 3 (values 3, 4) and 7, 8 (values 8, 9).
template <class T>
Scan<T> ramp() {
  return test::one_row<T>({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
}

DetectorConfig window_config(EstimatorKind estimator) {
  DetectorConfig c;
  c.estimator = estimator;
  c.train = 2;
  c.guard = 1;
  c.scale = 1.0;
  c.offset = 0.0;
  return c;
}

template <class T>
std::vector<float> noise_of(const DetectorConfig& config, const Scan<T>& scan) {
  Detector detector(config, scalar_backend(), OutputRequest{true, true, true});
  Detections out;
  detector.detect(scan.view(), out);
  return out.noise;
}

TYPED_TEST(EstimatorTest, InteriorWindow) {
  const auto scan = ramp<TypeParam>();
  EXPECT_FLOAT_EQ(noise_of(window_config(EstimatorKind::ca), scan)[5], 6.0f);
  EXPECT_FLOAT_EQ(noise_of(window_config(EstimatorKind::go), scan)[5], 8.5f);
  EXPECT_FLOAT_EQ(noise_of(window_config(EstimatorKind::so), scan)[5], 3.5f);
  auto os = window_config(EstimatorKind::os);
  for (int rank = 1; rank <= 4; ++rank) {
    os.rank = rank;
    const float sorted[] = {3, 4, 8, 9};
    EXPECT_FLOAT_EQ(noise_of(os, scan)[5], sorted[rank - 1]) << "rank " << rank;
  }
  auto tm = window_config(EstimatorKind::tm);
  tm.trim_lo = 1;
  tm.trim_hi = 1;
  EXPECT_FLOAT_EQ(noise_of(tm, scan)[5], 6.0f);  // (4 + 8) / 2
  tm.trim_lo = 0;
  tm.trim_hi = 2;
  EXPECT_FLOAT_EQ(noise_of(tm, scan)[5], 3.5f);  // CMLD: drop the two largest
}

TYPED_TEST(EstimatorTest, TruncatedWindowsUseTheCellsThatExist) {
  const auto scan = ramp<TypeParam>();
  auto ca = window_config(EstimatorKind::ca);
  ca.min_train_cells = 1;
  const auto z = noise_of(ca, scan);
  EXPECT_FLOAT_EQ(z[0], 3.5f);          // left side empty: bins 2, 3
  EXPECT_FLOAT_EQ(z[1], 4.5f);          // bins 3, 4
  EXPECT_FLOAT_EQ(z[2], 4.0f);          // bin 0 | bins 4, 5: (1 + 5 + 6) / 3
  EXPECT_FLOAT_EQ(z[9], 7.5f);          // right side empty: bins 6, 7

  auto go = window_config(EstimatorKind::go);
  go.min_train_cells = 1;
  EXPECT_FLOAT_EQ(noise_of(go, scan)[2], 5.5f);  // max(1, 5.5)
  EXPECT_FLOAT_EQ(noise_of(go, scan)[0], 3.5f);  // one side: its mean
  auto so = go;
  so.estimator = EstimatorKind::so;
  EXPECT_FLOAT_EQ(noise_of(so, scan)[2], 1.0f);

  auto os = window_config(EstimatorKind::os);
  os.min_train_cells = 1;
  os.rank = 2;  // of 4; in the 3-cell window at bin 2 it stays 2 (1.5 rounds up)
  EXPECT_FLOAT_EQ(noise_of(os, scan)[2], 5.0f);  // sorted 1, 5, 6
  os.rank = 4;  // the maximum stays the maximum
  EXPECT_FLOAT_EQ(noise_of(os, scan)[2], 6.0f);
}

TYPED_TEST(EstimatorTest, MinimumTrainingCellsSkipsTheCut) {
  const auto scan = ramp<TypeParam>();
  auto ca = window_config(EstimatorKind::ca);
  ca.min_train_cells = 3;
  Detector detector(ca, scalar_backend(), OutputRequest{true, true, true});
  Detections out;
  detector.detect(scan.view(), out);
  EXPECT_TRUE(std::isnan(out.noise[0]));  // 2 cells
  EXPECT_TRUE(std::isnan(out.threshold[1]));
  EXPECT_FALSE(std::isnan(out.noise[2]));  // 3 cells
  EXPECT_TRUE(std::isnan(out.noise[9]));
  for (const auto& d : out.points) EXPECT_NE(d.bin, 0u);
}

TYPED_TEST(EstimatorTest, ValueExactlyAtTheThresholdIsNotADetection) {
  // CUT 6 between cells of 4: Z = 4, T = 1 * 4 + 2 = 6.
  const auto scan = test::one_row<TypeParam>({4, 4, 6, 4, 4});
  auto c = window_config(EstimatorKind::ca);
  c.guard = 0;
  c.offset = 2.0;
  Detector at(c, scalar_backend(), OutputRequest{true, true, false});
  Detections out;
  at.detect(scan.view(), out);
  EXPECT_FLOAT_EQ(out.threshold[2], 6.0f);
  EXPECT_EQ(out.mask[2], 0);
  c.offset = 1.99;
  Detector below(c, scalar_backend(), OutputRequest{true, false, false});
  below.detect(scan.view(), out);
  EXPECT_EQ(out.mask[2], 1);

  DetectorConfig fixed;
  fixed.detector = DetectorKind::fixed;
  fixed.offset = 6.0;
  Detector level(fixed, scalar_backend(), OutputRequest{true, true, true});
  level.detect(scan.view(), out);
  EXPECT_EQ(out.count(), 0u);
  EXPECT_TRUE(std::isnan(out.noise[2]));  // no estimate for a fixed level
  fixed.offset = 5.0;
  Detector lower(fixed, scalar_backend());
  lower.detect(scan.view(), out);
  ASSERT_EQ(out.count(), 1u);
  EXPECT_EQ(out.points[0], (Detection{0, 2, 6.0f}));
}

TYPED_TEST(EstimatorTest, CfarIgnoresNothingAndHasNoOffset) {
  const auto scan = test::one_row<TypeParam>({2, 2, 5, 2, 2});
  auto c = window_config(EstimatorKind::ca);
  c.detector = DetectorKind::cfar;
  c.guard = 0;
  c.scale = 2.5;  // T = 5: not detected; 2.4 -> 4.8: detected
  Detector at(c, scalar_backend(), OutputRequest{true, true, false});
  Detections out;
  at.detect(scan.view(), out);
  EXPECT_EQ(out.mask[2], 0);
  c.scale = 2.4;
  Detector below(c, scalar_backend(), OutputRequest{true, true, false});
  below.detect(scan.view(), out);
  EXPECT_EQ(out.mask[2], 1);
}

TYPED_TEST(EstimatorTest, RangeGateAndInvalidAzimuths) {
  Scan<TypeParam> scan = Scan<TypeParam>::zeros(3, 8, 1.0);  // bin i at i + 0.5 m
  for (auto& x : scan.data) x = 100;
  scan.valid[1] = 0;
  DetectorConfig c;
  c.detector = DetectorKind::fixed;
  c.offset = 50;
  c.min_range_m = 2.0;   // from bin 2 (2.5 m)
  c.max_range_m = 5.5;   // to bin 5 (5.5 m, inclusive)
  Detector detector(c, scalar_backend(), OutputRequest{true, false, false});
  Detections out;
  detector.detect(scan.view(), out);
  ASSERT_EQ(out.count(), 8u);  // azimuths 0 and 2, bins 2..5
  for (const auto& d : out.points) {
    EXPECT_NE(d.azimuth, 1u);
    EXPECT_GE(d.bin, 2u);
    EXPECT_LE(d.bin, 5u);
  }
  EXPECT_EQ(out.points.front(), (Detection{0, 2, 100.0f}));
  EXPECT_EQ(out.points.back(), (Detection{2, 5, 100.0f}));
}

TYPED_TEST(EstimatorTest, EmptyAndTinyScans) {
  DetectorConfig c;
  Detector detector(c, scalar_backend(), OutputRequest{true, true, true});
  Detections out;
  Scan<TypeParam> empty = Scan<TypeParam>::zeros(0, 0);
  detector.detect(empty.view(), out);
  EXPECT_EQ(out.count(), 0u);
  Scan<TypeParam> one = test::one_row<TypeParam>({200});
  detector.detect(one.view(), out);  // no training cells at all
  EXPECT_EQ(out.count(), 0u);
  EXPECT_TRUE(std::isnan(out.threshold[0]));
}

TEST(Detector, PowerDomainComparesInPower) {
  // 20 counts = 10 dB: power 10 against a mean power of 1 (0 counts).
  const auto scan = test::one_row<std::uint8_t>({0, 0, 20, 0, 0});
  DetectorConfig c = window_config(EstimatorKind::ca);
  c.guard = 0;
  c.domain = Domain::power;
  c.scale = 1.0;
  c.offset = 8.9;  // T = 9.9 < 10
  Detector detector(c, scalar_backend(), OutputRequest{true, true, true});
  Detections out;
  detector.detect(scan.view(), out);
  EXPECT_DOUBLE_EQ(out.noise[2], 1.0f);
  EXPECT_EQ(out.mask[2], 1);
  c.offset = 9.1;
  Detector higher(c, scalar_backend(), OutputRequest{true, false, false});
  higher.detect(scan.view(), out);
  EXPECT_EQ(out.mask[2], 0);
  c.domain = Domain::amplitude;  // amplitude 10^(20/40) = 3.16 vs T = 1 + 2.2
  c.offset = 2.2;
  Detector amplitude(c, scalar_backend(), OutputRequest{true, false, false});
  amplitude.detect(scan.view(), out);
  EXPECT_EQ(out.mask[2], 0);
}

TEST(Detector, RejectsBadConfigsAndScans) {
  DetectorConfig c;
  c.train = -3;
  EXPECT_THROW(Detector{c}, ConfigError);
  Detector detector(DetectorConfig{}, scalar_backend());
  Detections out;
  ScanF32 scan = ScanF32::zeros(2, 50);
  scan.at(1, 7) = std::nanf("");
  try {
    detector.detect(scan.view(), out);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("azimuth 1, bin 7"), std::string::npos) << e.what();
  }
  ScanF32 bad_meta = ScanF32::zeros(2, 50);
  bad_meta.valid.resize(3);
  EXPECT_THROW(detector.detect(bad_meta.view(), out), InputError);
}

TEST(Detector, ReusesBuffersWithoutReallocation) {
  const ScanU8 scan = test::random_u8(40, 500, 7);
  Detector detector(DetectorConfig{}, scalar_backend(), OutputRequest{true, true, true});
  Detections out;
  detector.detect(scan.view(), out);
  out.points.reserve(out.points.size() + 1000);
  const auto* mask = out.mask.data();
  const auto* points = out.points.data();
  const auto* threshold = out.threshold.data();
  for (int i = 0; i < 3; ++i) detector.detect(scan.view(), out);
  EXPECT_EQ(out.mask.data(), mask);
  EXPECT_EQ(out.points.data(), points);
  EXPECT_EQ(out.threshold.data(), threshold);
}

}  // namespace
}  // namespace bfar
