// TM's histogram (cpu/trimmed_sums.hpp) against brute force: the trimmed sum
// against sorting the window (the window extremes are the ISAs', checked in
// row_ops_test.cpp). The kernel's masks are checked against the oracle in
// backend_parity_test.cpp; these pin the pieces on their own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "bfar/core/domain.hpp"
#include "bfar/cpu/trimmed_sums.hpp"

namespace bfar::cpu {
namespace {

std::vector<std::uint8_t> random_cells(std::mt19937_64& rng, std::size_t n, int hi) {
  std::uniform_int_distribution<int> value(0, hi);
  std::vector<std::uint8_t> v(n);
  for (auto& x : v) x = static_cast<std::uint8_t>(value(rng));
  return v;
}

TEST(TrimmedSums, EqualsTheSumOfTheSortedMiddleWithTiesAndEveryTrim) {
  std::mt19937_64 rng(17);
  for (const Domain domain : {Domain::raw, Domain::amplitude, Domain::power}) {
    const DomainTable& table = domain_table(domain);
    TrimmedSums sums(table.fixed.data());
    for (int trial = 0; trial < 400; ++trial) {
      const std::size_t left_cells = static_cast<std::size_t>(trial % 23);
      const std::size_t right_cells = static_cast<std::size_t>((trial / 23) % 19) + 1;
      // Few distinct values (many ties) every other trial; the whole range otherwise.
      const int top = trial % 2 ? 3 : 255;
      const auto left = random_cells(rng, left_cells, top);
      const auto right = random_cells(rng, right_cells, top);
      std::vector<std::uint8_t> sorted(left);
      sorted.insert(sorted.end(), right.begin(), right.end());
      std::sort(sorted.begin(), sorted.end());
      const auto n = static_cast<std::uint32_t>(sorted.size());
      for (std::uint32_t lo = 0; lo < n; ++lo) {
        for (std::uint32_t hi = 0; lo + hi < n; hi += 1 + hi / 3) {
          std::uint64_t expected = 0;
          for (std::uint32_t j = lo; j < n - hi; ++j) expected += table.fixed[sorted[j]];
          ASSERT_EQ(sums(left, right, lo, hi), expected)
              << "trial " << trial << ", lo " << lo << ", hi " << hi;
        }
      }
    }
  }
}

}  // namespace
}  // namespace bfar::cpu
