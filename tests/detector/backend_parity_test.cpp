// Every compiled backend but the oracle against the scalar oracle (Highway-
// style: each backend is a test parameter; one this machine cannot run is
// reported SKIPPED), and the oracle against a naive per-cell implementation.
// uint8 masks must be bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <utility>

#include "bfar/detector/detector.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"
#include "compiled_backends.hpp"
#include "naive_reference.hpp"
#include "same_bits.hpp"
#include "../scoped_env.hpp"
#include "test_scans.hpp"

namespace bfar {
namespace {

DetectorConfig random_config(std::mt19937_64& rng) {
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const auto real = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  DetectorConfig c;
  c.detector = static_cast<DetectorKind>(pick(0, 3));
  c.estimator = static_cast<EstimatorKind>(pick(0, 4));
  c.domain = static_cast<Domain>(pick(0, 2));
  c.train = pick(0, 3) == 0 ? 1 : pick(1, 25);
  c.guard = pick(0, 4);
  c.min_train_cells = pick(1, 2 * c.train);
  c.rank = pick(1, 2 * c.train);
  c.trim_lo = pick(0, c.train - 1);
  c.trim_hi = pick(0, 2 * c.train - 1 - c.trim_lo);
  c.scale = pick(0, 5) == 0 ? 0.0 : real(0.3, 3.0);
  const double unit = c.domain == Domain::raw ? 30.0 : c.domain == Domain::amplitude ? 5.0 : 50.0;
  c.offset = c.detector == DetectorKind::cfar ? 0.0 : real(0.0, unit);
  c.k = pick(1, 20);
  c.z_min = real(0.0, unit);
  if (pick(0, 3) == 0) {
    c.min_range_m = real(0.0, 5.0);
    c.max_range_m = c.min_range_m + real(0.5, 50.0);
  }
  return c;
}

ScanU8 random_scan(std::mt19937_64& rng, std::uint64_t seed) {
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const std::size_t azimuths = static_cast<std::size_t>(pick(1, 6));
  const std::size_t bins = static_cast<std::size_t>(pick(0, 4) == 0 ? pick(1, 8) : pick(9, 700));
  switch (pick(0, 4)) {
    case 0: return test::navtech_like(azimuths, bins, seed);
    case 1: {  // constant: every value is exactly at a CA threshold with a = 1, b = 0
      ScanU8 s = ScanU8::zeros(azimuths, bins);
      std::fill(s.data.begin(), s.data.end(), static_cast<std::uint8_t>(pick(0, 1) * 255));
      return s;
    }
    case 2: return test::random_u8(azimuths, bins, seed, 0, 3);  // many ties
    default: return test::random_u8(azimuths, bins, seed);
  }
}

TEST(ScalarOracle, AgreesWithTheNaiveImplementation) {
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 300; ++trial) {
    DetectorConfig c = random_config(rng);
    if (c.detector == DetectorKind::kstrongest) c.detector = DetectorKind::bfar;
    const ScanU8 scan = random_scan(rng, static_cast<std::uint64_t>(trial));
    Detector detector(c, scalar_backend(), OutputRequest{true, false, false});
    Detections out;
    detector.detect(scan.view(), out);
    ASSERT_EQ(out.mask, test::naive_mask(scan.view(), c))
        << "trial " << trial << ": " << describe(c) << " on " << scan.azimuths << "x" << scan.bins;
  }
}

class BackendParity : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { test::skip_unless_supported(GetParam()); }
};

// The oracle's detections of `scan` (mask only), then the backend's.
std::pair<Detections, Detections> masks_of(const DetectorConfig& c, const std::string& backend,
                                           const ScanU8& scan) {
  const OutputRequest mask_only{true, false, false};
  std::pair<Detections, Detections> out;
  Detector(c, scalar_backend(), mask_only).detect(scan.view(), out.first);
  Detector(c, backend, mask_only).detect(scan.view(), out.second);
  return out;
}

// Backends may take another path when maps are requested: test both.
void expect_uint8_parity(const std::string& backend_name, const OutputRequest& request,
                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 400; ++trial) {
    const DetectorConfig c = random_config(rng);
    ScanU8 scan = random_scan(rng, static_cast<std::uint64_t>(trial) + seed);
    if (scan.azimuths > 1 && trial % 7 == 0) scan.valid[0] = 0;
    const OutputRequest all{true, true, true};
    Detector oracle(c, scalar_backend(), all);
    Detector backend(c, backend_name, request);
    Detections expected, actual;
    oracle.detect(scan.view(), expected);
    backend.detect(scan.view(), actual);
    const std::string where = "trial " + std::to_string(trial) + ": " + describe(c);
    if (request.mask) {
      ASSERT_EQ(actual.mask, expected.mask) << where;
    }
    ASSERT_EQ(actual.points, expected.points) << where;
    // Maps compare as bit patterns (NaN where untested), sizes first.
    if (request.threshold) {
      ASSERT_TRUE(test::same_bits(actual.threshold, expected.threshold)) << where;
    }
    if (request.noise) {
      ASSERT_TRUE(test::same_bits(actual.noise, expected.noise)) << where;
    }
  }
}

TEST_P(BackendParity, Uint8MasksAreBitIdenticalToTheOracle) {
  expect_uint8_parity(GetParam(), OutputRequest{true, false, false}, 77);
}

TEST_P(BackendParity, Uint8PointsAreIdenticalWithoutAMask) {
  expect_uint8_parity(GetParam(), OutputRequest{false, false, false}, 78);
}

TEST_P(BackendParity, Uint8MapsAreBitIdenticalToTheOracle) {
  expect_uint8_parity(GetParam(), OutputRequest{true, true, true}, 79);
}

TEST_P(BackendParity, FullSizeScansForEveryEstimator) {
  // Oxford-size scans through the vector paths, every estimator and domain.
  const ScanU8 scan = test::navtech_like(40, 3768, 5);
  for (auto estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so,
                         EstimatorKind::os, EstimatorKind::tm})
    for (auto domain : {Domain::raw, Domain::amplitude, Domain::power}) {
      DetectorConfig c;
      c.estimator = estimator;
      c.domain = domain;
      c.trim_hi = 4;
      c.scale = domain == Domain::raw ? 1.2 : 3.0;
      c.offset = domain == Domain::raw ? 8.0 : 2.0;
      const auto [expected, actual] = masks_of(c, GetParam(), scan);
      ASSERT_GT(expected.count(), 0u) << describe(c);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c);
    }
}

// TM on Oxford-size rows with trims of every kind the vector paths tell
// apart: none on one side, the benchmark's 2 + 6, 8 a side (the largest the
// CPU's compare-exchange lists take), 9, 17 and 20 (the histogram; on OpenCL
// a sorted private list, or the complement where a truncated window at a
// range end is trimmed by more than half), in the raw domain (the uint16 screen)
// and the power domain (64-bit sums); and 127-cell sides of 255s, whose totals
// and limits reach the uint16 screen's range (254 * 255).
TEST_P(BackendParity, TrimmedMeansWithEveryKindOfTrim) {
  const ScanU8 navtech = test::navtech_like(12, 3768, 21);
  ScanU8 bright = test::navtech_like(4, 700, 22);
  for (std::size_t i = 0; i < bright.data.size(); ++i)
    if (i % 701 < 400) bright.data[i] = 255;
  const std::array<std::array<int, 2>, 7> trims{{{0, 1}, {1, 0}, {2, 6}, {8, 8}, {9, 0}, {0, 17}, {3, 20}}};
  for (auto domain : {Domain::raw, Domain::power})
    for (const auto& [lo, hi] : trims) {
      DetectorConfig c;
      c.estimator = EstimatorKind::tm;
      c.domain = domain;
      c.train = 20;
      c.trim_lo = lo;
      c.trim_hi = hi;
      c.scale = domain == Domain::raw ? 1.0 : 3.0;
      c.offset = domain == Domain::raw ? 20.0 : 2.0;
      const auto [expected, actual] = masks_of(c, GetParam(), navtech);
      ASSERT_GT(expected.count(), 0u) << describe(c);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c);
      c.train = 127;
      c.offset = 0.0;
      const auto [bright_expected, bright_actual] = masks_of(c, GetParam(), bright);
      ASSERT_EQ(bright_actual.mask, bright_expected.mask) << describe(c) << " on 255s";
    }
}

// k-strongest on Oxford-size rows, where the ties of the k-th value are
// found from the far end (the ISAs' mark_strongest_u8): Navtech-like rows,
// rows of four values (ties by the thousand, the k-th value's anywhere in
// the row), range gates whose ends are not multiples of a vector, and k
// from 1 to more than the candidates.
TEST_P(BackendParity, KStrongestTiesOnFullRows) {
  const ScanU8 navtech = test::navtech_like(12, 3768, 21);
  const ScanU8 ties = test::random_u8(12, 3768, 22, 58, 61);
  for (const ScanU8* scan : {&navtech, &ties})
    for (const int k : {1, 40, 333, 5000})
      for (const double z_min : {0.0, 60.0, 60.5})
        for (const double max_range : {0.0, 97.3}) {
          DetectorConfig c;
          c.detector = DetectorKind::kstrongest;
          c.k = k;
          c.z_min = z_min;
          if (max_range > 0.0) {
            c.min_range_m = 2.51;
            c.max_range_m = max_range;
          }
          const auto [expected, actual] = masks_of(c, GetParam(), *scan);
          ASSERT_GT(expected.count(), 0u) << describe(c);
          ASSERT_EQ(actual.mask, expected.mask) << describe(c);
        }
}

// A Detections object reused from call to call (what the batch APIs do):
// the cells a detector does not test (outside its range gate, invalid
// azimuths) come out 0 although the previous call, by another detector, set
// every cell to 1.
TEST_P(BackendParity, AReusedMaskKeepsNothingOfThePreviousCall) {
  const ScanU8 full = test::navtech_like(8, 3768, 11);
  ScanU8 gapped = test::navtech_like(8, 3768, 12);
  gapped.valid[2] = gapped.valid[5] = 0;
  DetectorConfig everything;  // every cell: fewer candidates than k, z_min 0
  everything.detector = DetectorKind::kstrongest;
  everything.k = 4000;
  everything.z_min = 0.0;
  const OutputRequest mask_only{true, false, false};
  for (auto estimator : {EstimatorKind::ca, EstimatorKind::os, EstimatorKind::tm})
    for (auto domain : {Domain::raw, Domain::power}) {
      DetectorConfig c;
      c.estimator = estimator;
      c.domain = domain;
      c.scale = domain == Domain::raw ? 1.2 : 3.0;
      c.offset = 2.0;
      c.min_range_m = 10.0;
      c.max_range_m = 120.0;
      Detector oracle(c, scalar_backend(), mask_only);
      Detector before(everything, GetParam(), mask_only);
      Detector backend(c, GetParam(), mask_only);
      Detections expected, actual;
      oracle.detect(gapped.view(), expected);
      before.detect(full.view(), actual);
      ASSERT_EQ(actual.count(), full.data.size()) << "the first call must set every cell";
      backend.detect(gapped.view(), actual);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c);
      ASSERT_EQ(actual.points, expected.points) << describe(c);
    }
}

// Windows wider than 127 cells per side: the vector kernels' uint16 sums
// hold 254 cells, so above that they take the 64-bit and reference paths;
// both sides of the switch are drawn.
TEST_P(BackendParity, WideWindowsOnBothSidesOfThe127CellSwitch) {
  std::mt19937_64 rng(314);
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (int trial = 0; trial < 60; ++trial) {
    DetectorConfig c = random_config(rng);
    if (c.detector == DetectorKind::kstrongest || c.detector == DetectorKind::fixed)
      c.detector = DetectorKind::bfar;
    c.train = trial % 2 ? pick(100, 127) : pick(128, 200);
    c.min_train_cells = pick(1, 2 * c.train);
    c.rank = pick(1, 2 * c.train);
    c.trim_lo = pick(0, c.train - 1);
    c.trim_hi = pick(0, 2 * c.train - 1 - c.trim_lo);
    c.min_range_m = 0.0;
    c.max_range_m = 1e9;
    const std::size_t bins = static_cast<std::size_t>(pick(2 * c.train, 1500));
    const ScanU8 scan = trial % 2 ? test::navtech_like(3, bins, static_cast<std::uint64_t>(trial))
                                  : test::random_u8(3, bins, static_cast<std::uint64_t>(trial), 0, 40);
    const auto [expected, actual] = masks_of(c, GetParam(), scan);
    ASSERT_EQ(actual.mask, expected.mask) << "trial " << trial << ": " << describe(c) << " on 3x" << bins;
  }
}

// Cells exactly at the threshold and a few ulps either side, in every domain:
// a cut x among windows of y, with b chosen so that T = a Z + b lands on
// value[x] for the windows that hold only y, then moved by ulps of value[x].
// Float fast paths must defer these cells to the exact test.
TEST_P(BackendParity, CellsAtTheThresholdEdge) {
  std::mt19937_64 rng(4242);
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  for (auto domain : {Domain::raw, Domain::amplitude, Domain::power})
    for (auto estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so})
      for (int trial = 0; trial < 4; ++trial) {
        const DomainTable& table = domain_table(domain);
        DetectorConfig c;
        c.detector = DetectorKind::bfar;
        c.estimator = estimator;
        c.domain = domain;
        c.train = std::array{3, 10, 20, 64}[static_cast<std::size_t>(trial)];
        c.guard = pick(0, 2);
        c.scale = pick(0, 1) ? 1.0 : 0.75;
        const int y = pick(0, 100), x = pick(y + 1, 200);
        const int m = estimator == EstimatorKind::ca ? 2 * c.train : c.train;
        const double z = static_cast<double>(table.fixed[static_cast<std::size_t>(y)] *
                                              static_cast<std::uint64_t>(m)) *
                         (table.unit / static_cast<double>(m));
        const double v = table.value[static_cast<std::size_t>(x)];
        const double ulp = std::nextafter(v, 2 * v + 1) - v;
        // Row 0: only y but one x in the middle (a pure window); the other
        // rows: y with x and y + 1 sprinkled in, so windows vary near it.
        const std::size_t bins = 8 * static_cast<std::size_t>(c.train + c.guard) + 64;
        ScanU8 scan = ScanU8::zeros(4, bins);
        for (std::size_t a = 0; a < scan.azimuths; ++a)
          for (std::size_t i = 0; i < bins; ++i) {
            const int r = pick(0, 99);
            scan.at(a, i) = static_cast<std::uint8_t>(a == 0 ? y : r < 6 ? x : r < 30 ? y + 1 : y);
          }
        scan.at(0, bins / 2) = static_cast<std::uint8_t>(x);
        bool detected = false, missed = false;
        for (int step = -3; step <= 3; ++step) {
          c.offset = v - c.scale * z + step * ulp;
          const auto [expected, actual] = masks_of(c, GetParam(), scan);
          ASSERT_EQ(actual.mask, expected.mask) << describe(c) << ", x " << x << ", y " << y;
          (expected.mask[bins / 2] ? detected : missed) = true;
        }
        // The sweep crossed the edge: the test reached the cells it is about.
        EXPECT_TRUE(detected && missed) << describe(c) << ", x " << x << ", y " << y;
      }
}

// OS where some values can never pass (v(x) <= a * v(0) + b): their level
// table entry is clamped to 0, so a vector path that trusted it would count
// the window's zeros. Up to an offset above every value, where no cell passes.
TEST_P(BackendParity, OsCellsBelowEveryThresholdStayUndetected) {
  for (const double offset : {40.0, 120.0, 254.5, 300.0}) {
    for (const int train : {4, 20}) {
      DetectorConfig c;
      c.estimator = EstimatorKind::os;
      c.train = train;
      c.guard = 2;
      c.rank = 3 * train / 2;
      c.scale = 1.0;
      c.offset = offset;
      // Zeros (every window's rank-th cell is 0) with one bright cell in 7.
      ScanU8 scan = ScanU8::zeros(4, 900);
      for (std::size_t i = 0; i < scan.data.size(); i += 7)
        scan.data[i] = static_cast<std::uint8_t>(std::min<std::size_t>(255, 60 + 3 * (i % 67)));
      const auto [expected, actual] = masks_of(c, GetParam(), scan);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c);
      if (offset > 255.0) {
        EXPECT_EQ(expected.count(), 0u) << describe(c);
      }
    }
  }
}

// OS on Oxford-size scans with windows on both sides of 32 cells a side,
// where the vector backends count a few candidates one by one (one 32-byte
// load per side) instead of the whole vector.
TEST_P(BackendParity, OsWindowsAroundThe32CellSide) {
  const ScanU8 scan = test::navtech_like(12, 3768, 21);
  for (const int train : {1, 8, 31, 32, 33, 64}) {
    for (const int rank : {1, train, 2 * train}) {
      DetectorConfig c;
      c.estimator = EstimatorKind::os;
      c.train = train;
      c.guard = 2;
      c.rank = rank;
      c.scale = 1.0;
      c.offset = 20.0;
      const auto [expected, actual] = masks_of(c, GetParam(), scan);
      ASSERT_GT(expected.count(), 0u) << describe(c);
      ASSERT_EQ(actual.mask, expected.mask) << describe(c);
    }
  }
}

// OS at the range ends, where each cell's window is cut short and has its
// own rank: bright rows with saturated cells next to both ends, and a < 1
// so the levels q[x] reach 254 and 255 (a window bin outside the row must
// count as no bin at every level), ranks and minimum cell counts drawn so
// some end cells have too few training cells.
TEST_P(BackendParity, OsRangeEndsAtTheTopLevels) {
  std::mt19937_64 rng(2718);
  const auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  std::size_t top_level_cuts = 0;
  for (int trial = 0; trial < 120; ++trial) {
    DetectorConfig c;
    c.estimator = EstimatorKind::os;
    c.domain = trial % 3 == 0 ? Domain::amplitude : Domain::raw;
    c.train = pick(1, 40);
    c.guard = pick(0, 3);
    c.rank = pick(1, 2 * c.train);
    c.min_train_cells = pick(1, 2 * c.train);
    c.scale = std::uniform_real_distribution<double>(0.8, 1.0)(rng);
    c.offset = std::uniform_real_distribution<double>(0.0, 1.5)(rng);
    const std::size_t reach = static_cast<std::size_t>(c.train + c.guard);
    const std::size_t bins = 2 * reach + static_cast<std::size_t>(pick(1, 200));
    ScanU8 scan = ScanU8::zeros(3, bins);
    for (std::uint8_t& x : scan.data) {
      const int r = pick(0, 9);
      x = static_cast<std::uint8_t>(r < 3 ? 255 : r < 5 ? 254 : pick(200, 253));
    }
    const auto [expected, actual] = masks_of(c, GetParam(), scan);
    ASSERT_EQ(actual.mask, expected.mask) << "trial " << trial << ": " << describe(c) << " on 3x" << bins;
    top_level_cuts += expected.count();
  }
  EXPECT_GT(top_level_cuts, 0u) << "no cell passed: the test reached no level";
}

// float32: a cell may differ from the oracle only if its value lies within
// a relative 1e-9 of the oracle's threshold (the vector path decides by
// prefix sums only beyond their error bound and sums the other cells in the
// oracle's order, so today there are none); differences are counted.
TEST_P(BackendParity, Float32DiffersOnlyAtTheThreshold) {
  std::mt19937_64 rng(99);
  std::size_t cells = 0, differing = 0;
  for (int trial = 0; trial < 250; ++trial) {
    const DetectorConfig c = random_config(rng);
    const ScanU8 base = random_scan(rng, static_cast<std::uint64_t>(trial) + 5000);
    ScanF32 scan = ScanF32::zeros(base.azimuths, base.bins);
    std::uniform_real_distribution<float> jitter(-0.5f, 0.5f);
    for (std::size_t i = 0; i < base.data.size(); ++i)
      scan.data[i] = static_cast<float>(base.data[i]) + (trial % 2 ? jitter(rng) : 0.0f);
    Detector oracle(c, scalar_backend(), OutputRequest{true, true, false});
    Detector backend(c, GetParam(), OutputRequest{true, false, false});
    Detections expected, actual;
    oracle.detect(scan.view(), expected);
    backend.detect(scan.view(), actual);
    for (std::size_t i = 0; i < expected.mask.size(); ++i) {
      ++cells;
      if (actual.mask[i] == expected.mask[i]) continue;
      ++differing;
      const double v = to_domain(scan.data[i], c.domain);
      const double t = expected.threshold[i];
      ASSERT_LE(std::abs(v - t), 1e-9 * std::max(std::abs(t), 1e-30))
          << "trial " << trial << ": " << describe(c) << " cell " << i;
    }
  }
  EXPECT_LE(differing, cells / 1000000 + 1) << differing << " of " << cells << " cells differ";
}

// AVX-512 carries two line screens for the amplitude and power domains (its
// own 512-bit one, AVX2's; cpu/row_ops.hpp, Avx512Screen) and runs the one
// this CPU prefers, so the parametrized tests above check only that one.
// BFAR_AVX512_SCREEN forces either: both must give the oracle's masks.
TEST(Avx512Screens, BothGiveTheOraclesMasksAndTheVariableIsChecked) {
  test::skip_unless_supported("avx512");
  const ScanU8 scan = test::navtech_like(24, 3768, 9);
  for (const char* width : {"512", "256"}) {
    const test::ScopedEnv forced("BFAR_AVX512_SCREEN", width);
    const std::string described = find_backend("avx512").describe();
    EXPECT_NE(described.find(width == std::string("512") ? "512-bit line screen" : "AVX2's line screen"),
              std::string::npos)
        << width << ": " << described;
    for (auto estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so})
      for (auto domain : {Domain::amplitude, Domain::power}) {
        DetectorConfig c;  // the paper's detector: CA 10 + 2 a side, a 1, b 20 (amplitude)
        c.estimator = estimator;
        c.domain = domain;
        c.train = 10;
        c.guard = 2;
        c.scale = 1.0;
        c.offset = domain == Domain::amplitude ? 20.0 : 400.0;
        const auto [expected, actual] = masks_of(c, "avx512", scan);
        ASSERT_GT(expected.count(), 0u) << width << " " << describe(c);
        ASSERT_EQ(actual.mask, expected.mask) << width << " " << describe(c);
      }
    expect_uint8_parity("avx512", OutputRequest{true, false, false}, 80);
  }
  const test::ScopedEnv wrong("BFAR_AVX512_SCREEN", "wide");
  try {
    Detector(DetectorConfig{}, "avx512");
    FAIL() << "BFAR_AVX512_SCREEN=wide was accepted";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("BFAR_AVX512_SCREEN: 'wide'"), std::string::npos) << e.what();
  }
}

// A build with the oracle only (no SIMD, no OpenCL) has nothing to compare.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BackendParity);
INSTANTIATE_TEST_SUITE_P(Compiled, BackendParity, ::testing::ValuesIn(test::fast_backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace bfar
