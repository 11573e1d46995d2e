// The exact lookup tables the vector and device backends decide by
// (core/estimator_tables.hpp): the table of one window size searched from
// another's equals the one searched from scratch, whatever the guess.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/estimator_tables.hpp"
#include "bfar/core/reference_rows.hpp"

namespace bfar {
namespace {

TEST(CountBelow, FromAnyGuessIsTheBisectionsCount) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::uint64_t u_max = std::uniform_int_distribution<std::uint64_t>(0, 5000)(rng);
    const double slope = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
    const double v = std::uniform_real_distribution<double>(-10.0, 6000.0)(rng);
    const auto threshold = [slope](std::uint64_t u) { return slope * static_cast<double>(u) + 3.0; };
    const std::uint64_t expected = reference::count_below(u_max, v, threshold);
    for (const std::uint64_t guess : {std::uint64_t{0}, u_max, u_max + 7, expected, expected + 1,
                                      expected > 0 ? expected - 1 : 0,
                                      std::uniform_int_distribution<std::uint64_t>(0, u_max)(rng)})
      ASSERT_EQ(reference::count_below_near(u_max, v, threshold, guess), expected)
          << "u_max " << u_max << " slope " << slope << " v " << v << " guess " << guess;
  }
  // Near the top of the 64-bit range the steps must not wrap.
  const std::uint64_t huge = (std::uint64_t{1} << 62) * 3;
  const auto steep = [](std::uint64_t u) { return static_cast<double>(u); };
  for (const double v : {0.0, 1e3, 1e18, 1.3e19, 1e30})
    for (const std::uint64_t guess : {std::uint64_t{0}, std::uint64_t{12345}, huge})
      ASSERT_EQ(reference::count_below_near(huge, v, steep, guess), reference::count_below(huge, v, steep))
          << "v " << v << " guess " << guess;
}

TEST(MeanLimits, SearchedFromAnotherWindowSizeAreTheSame) {
  int tables = 0;
  for (const Domain domain : {Domain::raw, Domain::amplitude, Domain::power})
    for (const DetectorKind kind : {DetectorKind::cfar, DetectorKind::bfar})
      for (const double a : {0.0, 1.0, 2.7, 10.357})
        for (const double b : {0.0, 20.0, -3.0}) {
          DetectorConfig c;
          c.detector = kind;
          c.estimator = EstimatorKind::ca;
          c.domain = domain;
          c.train = 20;
          c.scale = a;
          c.offset = domain == Domain::raw ? b : b / 4.0;
          const DomainTable& table = domain_table(domain);
          const auto full = reference::mean_limits(c, table, 40);
          for (const int m : {1, 2, 7, 20, 21, 39, 40, 41, 80}) {
            const auto expected = reference::mean_limits(c, table, m);
            ASSERT_EQ(reference::mean_limits_near(c, table, m, full, 40), expected)
                << describe(c) << " m " << m;
            ++tables;
          }
          // A poor guess (another table's entries at a very different size) is only slower.
          ASSERT_EQ(reference::mean_limits_near(c, table, 40, reference::mean_limits(c, table, 1), 80), full)
              << describe(c);
        }
  EXPECT_GT(tables, 500);
}

}  // namespace
}  // namespace bfar
