#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/error.hpp"

namespace bfar {
namespace {

// Expects validate() to throw a ConfigError naming `field` and `value`.
void expect_invalid(const DetectorConfig& config, const std::string& field,
                    const std::string& value) {
  try {
    validate(config);
    FAIL() << "no error for " << field << " = " << value;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.value(), value) << e.what();
    EXPECT_FALSE(e.reason().empty());
    EXPECT_NE(std::string(e.what()).find(field + " = " + value), std::string::npos) << e.what();
  }
}

TEST(DetectorConfig, DefaultsAreValid) {
  DetectorConfig c;
  EXPECT_NO_THROW(validate(c));
  EXPECT_EQ(c.full_window_cells(), 40);
  EXPECT_EQ(c.resolved_min_train_cells(), 20);
  EXPECT_EQ(c.resolved_rank(), 30);  // ceil(3/4 * 40)
}

TEST(DetectorConfig, ResolvedRankRoundsUp) {
  DetectorConfig c;
  c.train = 3;  // n = 6, 3/4 * 6 = 4.5
  EXPECT_EQ(c.resolved_rank(), 5);
  c.rank = 2;
  EXPECT_EQ(c.resolved_rank(), 2);
}

TEST(DetectorConfig, RejectsWindowFields) {
  DetectorConfig c;
  c.train = 0;
  expect_invalid(c, "train", "0");
  c.train = kMaxTrainPerSide + 1;
  expect_invalid(c, "train", std::to_string(kMaxTrainPerSide + 1));
  c = {};
  c.guard = -1;
  expect_invalid(c, "guard", "-1");
  c = {};
  c.min_train_cells = 41;
  expect_invalid(c, "min_train_cells", "41");
  c.min_train_cells = 0;
  expect_invalid(c, "min_train_cells", "0");
}

TEST(DetectorConfig, RejectsScaleAndOffset) {
  DetectorConfig c;
  c.scale = -0.5;
  expect_invalid(c, "scale", "-0.5");
  c.scale = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(c, "scale", "nan");
  c = {};
  c.offset = std::numeric_limits<double>::infinity();
  expect_invalid(c, "offset", "inf");
  c = {};
  c.detector = DetectorKind::cfar;
  c.offset = 3;
  expect_invalid(c, "offset", "3");
  c.offset = 0;
  EXPECT_NO_THROW(validate(c));
}

TEST(DetectorConfig, RejectsEstimatorParameters) {
  DetectorConfig c;
  c.estimator = EstimatorKind::os;
  c.rank = 0;
  expect_invalid(c, "rank", "0");
  c.rank = 41;
  expect_invalid(c, "rank", "41");
  c.rank = 40;
  EXPECT_NO_THROW(validate(c));
  c = {};
  c.estimator = EstimatorKind::tm;
  c.trim_lo = -1;
  expect_invalid(c, "trim_lo", "-1");
  c.trim_lo = 20;
  c.trim_hi = 20;
  expect_invalid(c, "trim_hi", "20");
  c.trim_hi = 19;
  EXPECT_NO_THROW(validate(c));
  // A sum that overflows int must not pass as "leaves a cell" (found by
  // fuzz/fuzz_detector_options.cpp: --trim 2147483647 1).
  c.trim_lo = std::numeric_limits<int>::max();
  c.trim_hi = 1;
  expect_invalid(c, "trim_hi", "1");
  c.trim_lo = 1;
  c.trim_hi = std::numeric_limits<int>::max();
  expect_invalid(c, "trim_hi", std::to_string(std::numeric_limits<int>::max()));
}

TEST(DetectorConfig, RejectsRangeGateAndKStrongest) {
  DetectorConfig c;
  c.min_range_m = -1;
  expect_invalid(c, "min_range_m", "-1");
  c = {};
  c.min_range_m = 5;
  c.max_range_m = 5;
  expect_invalid(c, "max_range_m", "5");
  c = {};
  c.detector = DetectorKind::kstrongest;
  c.k = 0;
  expect_invalid(c, "k", "0");
  c.k = 3;
  c.z_min = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(c, "z_min", "nan");
  // Window fields do not matter to k-strongest.
  c.z_min = 50;
  c.train = 0;
  EXPECT_NO_THROW(validate(c));
}

TEST(DetectorConfig, ParsesNames) {
  EXPECT_EQ(parse_detector("kstrongest"), DetectorKind::kstrongest);
  EXPECT_EQ(parse_estimator("tm"), EstimatorKind::tm);
  EXPECT_EQ(parse_domain("power"), Domain::power);
  try {
    parse_estimator("median", "--estimator");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "--estimator = median: expected one of ca|go|so|os|tm");
  }
  for (auto k : {DetectorKind::bfar, DetectorKind::cfar, DetectorKind::kstrongest, DetectorKind::fixed})
    EXPECT_EQ(parse_detector(to_string(k)), k);
}

TEST(DetectorConfig, DescribeNamesTheDetector) {
  DetectorConfig c;
  c.offset = 20;
  EXPECT_EQ(describe(c), "bfar ca train=20 guard=2 a=1 b=20 raw");
  c.detector = DetectorKind::kstrongest;
  EXPECT_EQ(describe(c), "kstrongest k=12 z_min=55 raw");
}

}  // namespace
}  // namespace bfar
