// The naive peer of `bfar bench` must detect what the library detects, or its
// times would compare different work: exactly on raw uint8 scans (CA, OS,
// k-strongest), and, in the amplitude and power domains where it sums pow()
// values in double instead of exact fixed point, up to cells at the threshold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include "bfar/bench/cases.hpp"
#include "bfar/bench/naive_detector.hpp"
#include "bfar/bench/input_scans.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar::bench {
namespace {

std::size_t differing_cells(const Detections& a, const Detections& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.mask.size(); ++i) n += a.mask[i] != b.mask[i];
  return n;
}

/// The first 100 azimuths of the benchmark's first input scan.
const ScanU8& input_scan() {
  static const ScanU8 scan = [] {
    const ScanU8 full = simulated_scans(1).front();
    ScanU8 part = ScanU8::zeros(100, full.bins);
    std::copy_n(full.data.begin(), part.data.size(), part.data.begin());
    return part;
  }();
  return scan;
}

class NaivePeer : public ::testing::TestWithParam<std::string> {};

TEST_P(NaivePeer, DetectsWhatTheOracleDetects) {
  const Case& c = find_case(GetParam());
  const ScanU8& scan = input_scan();
  Detector oracle(c.config, scalar_backend(), kBenchRequest);
  NaiveDetector naive(c.config);
  Detections expected, actual;
  oracle.detect(scan.view(), expected);
  naive.detect(scan.view(), actual);
  ASSERT_GT(expected.count(), 100u) << c.name;
  ASSERT_EQ(actual.mask.size(), expected.mask.size());
  if (c.config.domain == Domain::raw) {
    EXPECT_EQ(actual.mask, expected.mask) << c.name;
    EXPECT_EQ(actual.points, expected.points) << c.name;
  } else {
    // Double sums of pow() values against exact fixed-point ones: only cells
    // within rounding of their threshold may differ.
    EXPECT_LE(differing_cells(actual, expected), expected.count() / 1000 + 2) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, NaivePeer,
                         ::testing::Values("ca-train20", "ca-train10", "os-train20", "tm-train20",
                                           "bfar-paper", "cfar-power", "kstrongest"),
                         [](const auto& p) {
                           std::string name = p.param;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

TEST(NaivePeerErrors, FixedLevelAndGoSoAreNotImplemented) {
  DetectorConfig fixed;
  fixed.detector = DetectorKind::fixed;
  EXPECT_THROW(NaiveDetector{fixed}, ConfigError);
  for (const auto estimator : {EstimatorKind::go, EstimatorKind::so}) {
    DetectorConfig c;
    c.estimator = estimator;
    EXPECT_THROW(NaiveDetector{c}, ConfigError);
  }
}

}  // namespace
}  // namespace bfar::bench
