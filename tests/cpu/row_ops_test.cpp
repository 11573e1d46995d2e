// The line screen row op of each ISA on its own (row_ops.hpp, LineScreen),
// against the exact integer test, and the prefix sums it reads. The
// backends' masks are checked against the oracle in backend_parity_test.cpp;
// this pins the screen's contract directly, for the screen each ISA's row
// ops carry: AVX2's, and both of AVX-512's (its own 512-bit one and AVX2's,
// row_ops.hpp's Avx512Screen), whichever this CPU's backend picks. AVX-512
// decides the raw domain by its limit table, so its screen is checked there
// only here.
//
// Contract: a cell marked 1 is a detection, a cell left 0 and not listed is
// not, and the listed (undecided) cells are ascending, each once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/estimator_tables.hpp"
#include "bfar/cpu/line_screen.hpp"
#include "bfar/cpu/row_ops.hpp"

namespace bfar::cpu {
namespace {

struct Isa {
  const char* name;
  bool (*supported)() noexcept;
  const RowOps& (*ops)();
};
const RowOps& avx512_wide() { return avx512_row_ops(Avx512Screen::wide); }
const RowOps& avx512_narrow() { return avx512_row_ops(Avx512Screen::avx2); }
void PrintTo(const Isa& isa, std::ostream* os) { *os << isa.name; }

class LineScreenRowOp : public testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (!GetParam().supported()) GTEST_SKIP() << GetParam().name << " is not supported by this CPU";
  }
};

// Navtech-like counts (mostly low, some strong returns), stretches of one
// value (every cell of such a stretch sits exactly on a CA threshold with
// a = 1, b = 0) and cells one count either side of the raw threshold.
std::vector<std::uint8_t> test_row(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::uint8_t> x(n);
  std::exponential_distribution<double> speckle(1.0 / 12.0);
  std::uniform_int_distribution<int> pick(0, 99), value(0, 255);
  for (auto& v : x) v = static_cast<std::uint8_t>(std::min(255.0, speckle(rng)));
  for (std::size_t i = 0; i < n; ++i) {
    const int p = pick(rng);
    if (p < 3) x[i] = static_cast<std::uint8_t>(value(rng));
    else if (p < 5 && i + 40 < n) std::fill(x.begin() + static_cast<long>(i), x.begin() + static_cast<long>(i) + 40,
                                           static_cast<std::uint8_t>(value(rng) / 4));
  }
  return x;
}

TEST_P(LineScreenRowOp, SureAndRejectedCellsAgreeWithTheExactTest) {
  const RowOps& ops = GetParam().ops();
  ASSERT_NE(ops.line_screen_u16, nullptr);
  std::mt19937_64 rng(91);
  struct Ab { double a, b; };
  const Ab settings[] = {{1.0, 0.0}, {1.0, 20.0}, {2.0, 0.0}, {0.5, 5.0}, {1.3, 7.5}, {0.0, 30.0}, {3.0, 0.25}};
  int screened = 0, undecided_total = 0, sure_total = 0, integral = 0, raw_integral = 0, float_only = 0;
  for (const Domain domain : {Domain::raw, Domain::amplitude, Domain::power})
    for (const EstimatorKind estimator : {EstimatorKind::ca, EstimatorKind::go, EstimatorKind::so})
      for (const Ab ab : settings)
        for (const int train : {1, 10, 20, 64}) {
          DetectorConfig c;
          c.detector = DetectorKind::bfar;
          c.estimator = estimator;
          c.domain = domain;
          c.train = train;
          c.guard = 2;
          c.scale = ab.a;
          c.offset = domain == Domain::raw ? ab.b : ab.b / 4.0;
          const DomainTable& table = domain_table(domain);
          const int m = estimator == EstimatorKind::ca ? 2 * train : train;
          const auto built = make_line_screen(c, table, m);
          if (!built) continue;
          // Where the lines have an integer form, the float form is checked too.
          std::vector<LineScreen> forms{*built};
          if (built->x_scale != 0) {
            ++(domain == Domain::raw ? raw_integral : integral);
            forms.push_back(*built);
            forms.back().x_scale = 0;
          } else if (domain != Domain::raw) {
            ++float_only;
          }
          for (const LineScreen& screen : forms) {
            ++screened;
            const auto limit = reference::mean_limits(c, table, m);
            const WindowStat stat = estimator == EstimatorKind::go   ? WindowStat::max_side
                                    : estimator == EstimatorKind::so ? WindowStat::min_side
                                                                     : WindowStat::sum;
            const std::size_t n = 300 + std::uniform_int_distribution<std::size_t>(0, 200)(rng);
            const std::vector<std::uint8_t> x = test_row(rng, n);
            std::vector<std::uint16_t> p(n + 1);
            ops.prefix_u16(x.data(), n, p.data());
            const std::size_t t = static_cast<std::size_t>(train), g = 2, lo = t + g, hi = n - t - g;
            std::vector<std::uint8_t> mask(n, 7);
            std::vector<std::uint32_t> undecided(hi - lo + kListSlack);
            std::size_t open = 0;
            const std::size_t done = ops.line_screen_u16(x.data(), p.data(), lo, hi, train, c.guard, stat,
                                                         screen, mask.data(), undecided.data(), &open);
            ASSERT_EQ(done, hi);
            std::vector<bool> listed(n, false);
            for (std::size_t k = 0; k < open; ++k) {
              ASSERT_TRUE(k == 0 || undecided[k] > undecided[k - 1]) << "undecided cells out of order";
              ASSERT_GE(undecided[k], lo);
              ASSERT_LT(undecided[k], hi);
              listed[undecided[k]] = true;
            }
            for (std::size_t i = lo; i < hi; ++i) {
              std::uint64_t left = 0, right = 0;
              for (std::size_t j = i - g - t; j < i - g; ++j) left += table.fixed[x[j]];
              for (std::size_t j = i + g + 1; j <= i + g + t; ++j) right += table.fixed[x[j]];
              const std::uint64_t u = stat == WindowStat::sum        ? left + right
                                      : stat == WindowStat::max_side ? std::max(left, right)
                                                                     : std::min(left, right);
              const bool detection = u < limit[x[i]];
              const std::string where = std::string(GetParam().name) + " " + describe(c) +
                                        (screen.x_scale != 0 ? " (integer lines)" : " (float lines)") +
                                        " cell " + std::to_string(i) + " x " + std::to_string(x[i]);
              ASSERT_TRUE(mask[i] == 0 || mask[i] == 1) << where;
              if (mask[i] == 1) {
                ASSERT_TRUE(detection) << "marked a detection: " << where;
                ASSERT_FALSE(listed[i]) << "marked and listed: " << where;
                ++sure_total;
              } else if (listed[i]) {
                ++undecided_total;
              } else {
                ASSERT_FALSE(detection) << "rejected a detection: " << where;
              }
            }
          }
        }
  EXPECT_GT(screened, 100);
  EXPECT_GT(integral, 50);        // both forms of the amplitude and power lines were checked
  EXPECT_GT(float_only, 5);       // and screens too wide for int16 (m > 64) keep float lines
  EXPECT_GT(raw_integral, 20);    // the raw domain's integer line (whole a) and its float form
  EXPECT_GT(sure_total, 0);       // the raw domain decides detections in float
  EXPECT_GT(undecided_total, 0);  // and cells on the threshold are left to the exact test
}

// The uint16 prefix sums every CA/GO/SO path reads: p[i] = x[0] + ... +
// x[i-1] mod 2^16 for every length (whole vectors, tails, none), on rows
// that wrap (all 255) and on Navtech-like rows; nothing past p[n] is written.
class PrefixSumsRowOp : public LineScreenRowOp {};

TEST_P(PrefixSumsRowOp, AreTheModularSumsForEveryLength) {
  const RowOps& ops = GetParam().ops();
  std::mt19937_64 rng(17);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 100; ++n) lengths.push_back(n);
  for (const std::size_t n : {255, 256, 257, 1000, 3768, 4095}) lengths.push_back(n);
  for (const auto prefix : {ops.prefix_u16, ops.screen_prefix_u16}) {
    if (prefix == nullptr) continue;
    for (const std::size_t n : lengths) {
      for (const bool full : {false, true}) {
        std::vector<std::uint8_t> x = full ? std::vector<std::uint8_t>(n, 255) : test_row(rng, n);
        std::vector<std::uint16_t> p(n + 2, 0xBEEF);
        prefix(x.data(), n, p.data());
        std::uint16_t sum = 0;
        for (std::size_t i = 0; i <= n; ++i) {
          ASSERT_EQ(p[i], sum) << GetParam().name << " n " << n << (full ? " (all 255)" : "") << " at " << i;
          if (i < n) sum = static_cast<std::uint16_t>(sum + x[i]);
        }
        ASSERT_EQ(p[n + 1], 0xBEEF) << GetParam().name << " wrote past p[n], n " << n;
      }
    }
  }
}

// TM's window extremes: high[j] / low[j] are the max / min of x[j .. j + t)
// for every window that fits, for spans that are and are not powers of two,
// windows as long as the row, and rows shorter than a vector.
class WindowExtremesRowOp : public LineScreenRowOp {};

TEST_P(WindowExtremesRowOp, AreEveryWindowsMaxAndMin) {
  const RowOps& ops = GetParam().ops();
  ASSERT_NE(ops.window_extremes_u8, nullptr);
  std::mt19937_64 rng(29);
  for (const std::size_t n : {1, 7, 31, 32, 33, 100, 3768})
    for (std::size_t t = 1; t <= std::min<std::size_t>(n, 70); ++t) {
      const std::vector<std::uint8_t> x = test_row(rng, n);
      std::vector<std::uint8_t> high(n), low(n);
      ops.window_extremes_u8(x.data(), n, t, high.data(), low.data());
      for (std::size_t j = 0; j + t <= n; ++j) {
        const auto [lo, hi] = std::minmax_element(x.begin() + static_cast<long>(j), x.begin() + static_cast<long>(j + t));
        ASSERT_EQ(high[j], *hi) << GetParam().name << " n " << n << " t " << t << " j " << j;
        ASSERT_EQ(low[j], *lo) << GetParam().name << " n " << n << " t " << t << " j " << j;
      }
    }
}

// TM's trims of 32 cells (row_ops.hpp, extreme_lists_u8): row k holds each
// lane's (k+1)-th largest or smallest window cell, as sorting the lane's
// window gives it: every count up to kTrimLists, windows of 1 to 127 cells a
// side, rows with ties, zeros and 255s.
class ExtremeListsRowOp : public LineScreenRowOp {};

TEST_P(ExtremeListsRowOp, AreEachLanesSortedTrims) {
  const RowOps& ops = GetParam().ops();
  ASSERT_NE(ops.extreme_lists_u8, nullptr);
  std::mt19937_64 rng(31);
  std::uniform_int_distribution<int> pick(0, 3);
  for (const std::size_t t : {1, 2, 7, 31, 127}) {
    const std::size_t g = t % 3, n = 32 + 2 * (t + g) + 5;
    std::vector<std::uint8_t> x = test_row(rng, n);
    for (auto& v : x)
      if (pick(rng) == 0) v = pick(rng) == 0 ? 255 : 0;
    const std::uint8_t* left = x.data() + 2;  // cells c = 2 + t + g .. + 31
    const std::uint8_t* right = left + t + g + 1 + g;
    for (unsigned count = 1; count <= kTrimLists && count <= 2 * t; ++count)
      for (const bool largest : {false, true}) {
        std::vector<std::uint8_t> out(32 * count);
        ops.extreme_lists_u8(left, right, t, count, largest, out.data());
        for (std::size_t lane = 0; lane < 32; ++lane) {
          std::vector<std::uint8_t> w(left + lane, left + lane + t);
          w.insert(w.end(), right + lane, right + lane + t);
          std::sort(w.begin(), w.end());
          if (largest) std::reverse(w.begin(), w.end());
          for (unsigned k = 0; k < count; ++k)
            ASSERT_EQ(out[32 * k + lane], w[k]) << GetParam().name << " t " << t << " count " << count
                                                 << (largest ? " largest" : " smallest") << " lane " << lane
                                                 << " k " << k;
        }
      }
  }
}

// The float rows' prefix sums and fast test (row_ops.hpp): every prefix sum
// within the bound the kernel gives the test, and every cell the test
// decides decided as the reference's sums in order decide it (one running
// sum through both sides for CA, one per side for GO/SO); the cells it lists
// include those exactly on their threshold.
class FloatPrefixRowOp : public LineScreenRowOp {};

// Nonnegative rows: Navtech-like counts as they are (whole numbers, so many
// cells sit exactly on a CA threshold with a = 1), or mapped to the power
// domain with a few saturated spikes (a dynamic range of 10^12).
std::vector<double> float_row(std::mt19937_64& rng, std::size_t n, bool power) {
  const std::vector<std::uint8_t> counts = test_row(rng, n);
  std::vector<double> v(n);
  std::uniform_int_distribution<int> pick(0, 499);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = pick(rng) == 0 ? 250.0 : counts[i];
    v[i] = power ? to_domain(x, Domain::power) : x;
  }
  return v;
}

TEST_P(FloatPrefixRowOp, DecidesAsTheReferenceSumsInOrderAndListsTheRest) {
  const RowOps& ops = GetParam().ops();
  ASSERT_NE(ops.prefix_f64, nullptr);
  ASSERT_NE(ops.prefix_test_f64, nullptr);
  std::mt19937_64 rng(43);
  int decided = 0, listed_total = 0, rows = 0, listed_power = 0;
  for (const bool power : {false, true})
    for (const WindowStat stat : {WindowStat::sum, WindowStat::max_side, WindowStat::min_side})
      for (const int train : {1, 10, 20})
        for (const double a : {1.0, 0.5, 10.357})
          for (const double b : {0.0, 20.0}) {
            ++rows;
            const std::size_t n = 300 + std::uniform_int_distribution<std::size_t>(0, 200)(rng);
            const std::vector<double> v = float_row(rng, n, power);
            std::vector<double> p(n + 2, -7.0);
            ops.prefix_f64(v.data(), n, p.data());
            ASSERT_EQ(p[n + 1], -7.0) << GetParam().name << ": wrote past p[n]";
            const double error = 1.1 * static_cast<double>(n + 16) * 0x1p-53;  // relative, as the kernel's
            long double exact = 0;
            for (std::size_t i = 0; i <= n; ++i) {
              ASSERT_LE(std::abs(static_cast<long double>(p[i]) - exact), error * exact) << GetParam().name << " p[" << i << "]";
              if (i < n) exact += v[i];
            }
            const std::size_t t = static_cast<std::size_t>(train), g = 2, lo = t + g, hi = n - t - g;
            const int cells = stat == WindowStat::sum ? 2 * train : train;
            const double inv = 1.0 / cells;
            std::vector<std::uint8_t> mask(n, 7);
            std::vector<std::uint32_t> undecided(hi - lo + kListSlack);
            std::size_t open = 0;
            ASSERT_EQ(ops.prefix_test_f64(v.data(), p.data(), lo, hi, train, 2, stat, inv, a, b, error,
                                          mask.data(), undecided.data(), &open),
                      hi);
            std::vector<bool> listed(n, false);
            for (std::size_t k = 0; k < open; ++k) {
              ASSERT_TRUE(k == 0 || undecided[k] > undecided[k - 1]) << "undecided cells out of order";
              listed[undecided[k]] = true;
            }
            for (std::size_t i = lo; i < hi; ++i) {
              double left = 0, right = 0;
              for (std::size_t j = i - g - t; j < i - g; ++j) left += v[j];
              if (stat == WindowStat::sum) right = left;
              for (std::size_t j = i + g + 1; j <= i + g + t; ++j) right += v[j];
              const double z = stat == WindowStat::sum        ? right * inv
                               : stat == WindowStat::max_side ? std::max(left * inv, right * inv)
                                                              : std::min(left * inv, right * inv);
              const bool detection = v[i] > a * z + b;
              const std::string where = std::string(GetParam().name) + (power ? " power" : " counts") +
                                        " stat " + std::to_string(static_cast<int>(stat)) + " train " +
                                        std::to_string(train) + " a " + std::to_string(a) + " b " +
                                        std::to_string(b) + " cell " + std::to_string(i);
              if (listed[i]) {
                ASSERT_EQ(mask[i], 0) << "listed and marked: " << where;
                ++listed_total;
                listed_power += power;
              } else {
                ASSERT_EQ(mask[i], detection ? 1 : 0) << where;
                ++decided;
              }
            }
          }
  EXPECT_GT(rows, 100);
  EXPECT_GT(listed_total, 0);                 // cells on their threshold are left to the reference
  // Most listed cells are on their threshold (whole counts) or behind a saturated spike.
  EXPECT_GT(decided, 10 * listed_total) << listed_power << " listed in power rows";
}

// Every ISA table, and the name of each in the test names.
const Isa kAvx2{"avx2", cpu_supports_avx2, avx2_row_ops};
const Isa kAvx512Wide{"avx512_wide", cpu_supports_avx512, avx512_wide};
const Isa kAvx512Avx2Screen{"avx512_avx2screen", cpu_supports_avx512, avx512_narrow};
std::string isa_name(const testing::TestParamInfo<Isa>& param) { return param.param.name; }

// The float ops are the same in both AVX-512 tables.
INSTANTIATE_TEST_SUITE_P(Isas, FloatPrefixRowOp, testing::Values(kAvx2, kAvx512Wide), isa_name);
INSTANTIATE_TEST_SUITE_P(Isas, ExtremeListsRowOp, testing::Values(kAvx2, kAvx512Wide), isa_name);
INSTANTIATE_TEST_SUITE_P(Isas, WindowExtremesRowOp, testing::Values(kAvx2, kAvx512Wide, kAvx512Avx2Screen),
                         isa_name);
INSTANTIATE_TEST_SUITE_P(Isas, PrefixSumsRowOp, testing::Values(kAvx2, kAvx512Wide, kAvx512Avx2Screen),
                         isa_name);
INSTANTIATE_TEST_SUITE_P(Isas, LineScreenRowOp, testing::Values(kAvx2, kAvx512Wide, kAvx512Avx2Screen),
                         isa_name);

}  // namespace
}  // namespace bfar::cpu
