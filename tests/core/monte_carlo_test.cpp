// Monte Carlo checks of every false-alarm and detection formula, run through
// the real detector (scalar oracle) on exponential noise.
//
// Each trial is one azimuth whose only tested cell is the CUT (the range gate
// selects it), so trials are independent and the count of detections is
// binomial. The tolerance is 4.5 standard deviations of that binomial; each
// case also asserts that the test has the power to see an off-by-one in n —
// the sum divided by n-1 or n+1 cells — which moves the prediction by at
// least 1.5 tolerances (6.75 sigma: such a bug fails the test almost surely).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar {
namespace {

struct Case {
  std::string name;
  DetectorConfig config;  // scale, offset, estimator, window
  std::size_t bins = 0;   // row length
  std::size_t cut = 0;    // tested bin
  double noise_power = 1.0;
  double snr = 0.0;  // 0: false alarms; > 0: Swerling-I target in the CUT
  int trials = 400000;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name << " (" << describe(c.config) << ")"; }

// Detections at the CUT over `trials` rows, in chunks to bound memory.
double detection_rate(const Case& c, std::uint64_t seed) {
  DetectorConfig config = c.config;
  config.min_range_m = static_cast<double>(c.cut) + 0.25;  // 1 m bins: bin i at i + 0.5 m
  config.max_range_m = static_cast<double>(c.cut) + 0.75;
  Detector detector(config, scalar_backend());
  std::mt19937_64 rng(seed);
  const auto exponential = [&](double mean) {
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    return -mean * std::log1p(-u);
  };
  constexpr int kChunk = 50000;
  ScanF32 scan = ScanF32::zeros(kChunk, c.bins, 1.0);
  Detections out;
  long detections = 0;
  for (int done = 0; done < c.trials; done += kChunk) {
    for (std::size_t a = 0; a < scan.azimuths; ++a)
      for (std::size_t i = 0; i < c.bins; ++i)
        scan.at(a, i) = static_cast<float>(
            exponential(i == c.cut ? c.noise_power * (1.0 + c.snr) : c.noise_power));
    detector.detect(scan.view(), out);
    detections += static_cast<long>(out.count());
  }
  const int trials = (c.trials + kChunk - 1) / kChunk * kChunk;
  return static_cast<double>(detections) / trials;
}

double predicted(const Case& c, double scale) {
  const WindowCells cells = window_ranges(c.cut, c.bins, c.config.train, c.config.guard).cells();
  const Estimator est = estimator_at(c.config, cells);
  const double b = c.config.detector == DetectorKind::cfar ? 0.0 : c.config.offset;
  return c.snr > 0 ? pd(est, cells, scale, b, c.noise_power, c.snr)
                   : pfa(est, cells, scale, b, c.noise_power);
}

class MonteCarlo : public ::testing::TestWithParam<Case> {};

TEST_P(MonteCarlo, DetectorMatchesTheFormula) {
  const Case& c = GetParam();
  const double p = predicted(c, c.config.scale);
  const int trials = (c.trials + 49999) / 50000 * 50000;
  const double tolerance = 4.5 * std::sqrt(p * (1.0 - p) / trials);
  ASSERT_GT(p, 1e-3) << "too rare to test with " << trials << " trials";

  // Power: dividing the window sum by one cell more or fewer must be seen.
  const WindowCells cells = window_ranges(c.cut, c.bins, c.config.train, c.config.guard).cells();
  const double n = cells.total();
  for (double wrong : {(n - 1.0) / n, (n + 1.0) / n}) {
    if (cells.total() == 1 && wrong < 1.0) continue;
    EXPECT_GT(std::abs(predicted(c, c.config.scale / wrong) - p), 1.5 * tolerance)
        << c.name << ": no power against a sum divided by " << n * wrong << " cells";
  }

  const double measured = detection_rate(c, 12345);
  RecordProperty("predicted", std::to_string(p));
  RecordProperty("measured", std::to_string(measured));
  RecordProperty("tolerance", std::to_string(tolerance));
  EXPECT_NEAR(measured, p, tolerance) << c.name << " (" << describe(c.config) << "), cells "
                                      << cells.left << "+" << cells.right;
}

DetectorConfig config(EstimatorKind estimator, int train, int guard, double pfa_ub_target,
                      double offset = 0.0) {
  DetectorConfig c;
  c.detector = offset > 0 ? DetectorKind::bfar : DetectorKind::cfar;
  c.estimator = estimator;
  c.train = train;
  c.guard = guard;
  c.min_train_cells = 1;
  c.rank = (3 * 2 * train + 3) / 4;
  c.trim_lo = 2;
  c.trim_hi = 6;
  const WindowCells full{train, train};
  c.scale = scale_for_pfa_ub(estimator_at(c, full), full, pfa_ub_target);
  c.offset = offset;
  return c;
}

std::vector<Case> cases() {
  std::vector<Case> all;
  const EstimatorKind kinds[] = {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so,
                                 EstimatorKind::os, EstimatorKind::tm};
  for (EstimatorKind kind : kinds) {
    const std::string name(to_string(kind));
    // Full window, CA-CFAR style (b = 0), with a noise power that is not 1.
    all.push_back({name + "_full", config(kind, 16, 2, 0.02), 37, 18, 3.7});
    // BFAR: Pfa = Pfa_ub * exp(-b / mu).
    all.push_back({name + "_bfar", config(kind, 16, 2, 0.1, 3.0), 37, 18, 2.5});
    // Truncated at the start of the range axis: left side empty.
    all.push_back({name + "_edge", config(kind, 16, 2, 0.02), 19, 0, 1.0});
    // Truncated asymmetrically: 3 cells left, 16 right.
    all.push_back({name + "_asym", config(kind, 16, 2, 0.02), 24, 5, 1.0});
    // Detection probability of a Swerling-I target of SNR 10 (10 dB).
    all.push_back({name + "_pd", config(kind, 16, 2, 1e-3, 2.0), 37, 18, 1.0, 10.0, 250000});
  }
  return all;
}

INSTANTIATE_TEST_SUITE_P(Estimators, MonteCarlo, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

}  // namespace
}  // namespace bfar
