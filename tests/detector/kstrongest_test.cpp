#include <gtest/gtest.h>

#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"
#include "test_scans.hpp"

namespace bfar {
namespace {

std::vector<std::uint32_t> kept_bins(const ScanU8& scan, int k, double z_min,
                                     double min_range = 0.0) {
  DetectorConfig c;
  c.detector = DetectorKind::kstrongest;
  c.k = k;
  c.z_min = z_min;
  c.min_range_m = min_range;
  Detector detector(c, scalar_backend());
  Detections out;
  detector.detect(scan.view(), out);
  std::vector<std::uint32_t> bins;
  for (const auto& d : out.points) bins.push_back(d.bin);
  return bins;
}

using Bins = std::vector<std::uint32_t>;

TEST(KStrongest, KeepsTheLargestInBinOrder) {
  const auto scan = test::one_row<std::uint8_t>({10, 80, 30, 90, 70, 20});
  EXPECT_EQ(kept_bins(scan, 3, 0), (Bins{1, 3, 4}));
  EXPECT_EQ(kept_bins(scan, 1, 0), (Bins{3}));
  EXPECT_EQ(kept_bins(scan, 10, 0), (Bins{0, 1, 2, 3, 4, 5}));
}

TEST(KStrongest, TiesGoToTheFartherBin) {
  const auto scan = test::one_row<std::uint8_t>({5, 9, 9, 3, 9, 1});
  EXPECT_EQ(kept_bins(scan, 2, 0), (Bins{2, 4}));
  EXPECT_EQ(kept_bins(scan, 1, 0), (Bins{4}));
}

TEST(KStrongest, ZMinIsInclusive) {
  const auto scan = test::one_row<std::uint8_t>({55, 54, 56, 10});
  EXPECT_EQ(kept_bins(scan, 12, 55), (Bins{0, 2}));
  EXPECT_EQ(kept_bins(scan, 12, 57), (Bins{}));
}

TEST(KStrongest, RespectsTheRangeGateAndIsPerAzimuth) {
  ScanU8 scan = ScanU8::zeros(2, 4, 1.0);
  const std::uint8_t values[] = {99, 60, 70, 80, 10, 20, 30, 40};
  std::copy(std::begin(values), std::end(values), scan.data.begin());
  DetectorConfig c;
  c.detector = DetectorKind::kstrongest;
  c.k = 2;
  c.z_min = 15;
  c.min_range_m = 1.0;  // bin 0 (0.5 m) excluded
  Detector detector(c, scalar_backend());
  Detections out;
  detector.detect(scan.view(), out);
  ASSERT_EQ(out.count(), 4u);
  EXPECT_EQ(out.points[0], (Detection{0, 2, 70}));
  EXPECT_EQ(out.points[1], (Detection{0, 3, 80}));
  EXPECT_EQ(out.points[2], (Detection{1, 2, 30}));
  EXPECT_EQ(out.points[3], (Detection{1, 3, 40}));
}

TEST(KStrongest, FloatScansAndDomains) {
  const auto scan = test::one_row<float>({1.5f, 2.5f, 2.5f, 0.5f});
  DetectorConfig c;
  c.detector = DetectorKind::kstrongest;
  c.k = 2;
  c.z_min = std::pow(10.0, 1.0 / 20.0);  // power of 1.0 count
  c.domain = Domain::power;
  Detector detector(c, scalar_backend());
  Detections out;
  detector.detect(scan.view(), out);
  ASSERT_EQ(out.count(), 2u);
  EXPECT_EQ(out.points[0].bin, 1u);
  EXPECT_EQ(out.points[1].bin, 2u);
}

}  // namespace
}  // namespace bfar
