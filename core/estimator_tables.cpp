#include "bfar/core/estimator_tables.hpp"

#include <algorithm>

#include "bfar/core/reference_rows.hpp"

namespace bfar::reference {

std::vector<Estimator> estimators_by_cells(const DetectorConfig& c) {
  std::vector<Estimator> out;
  if (!c.uses_estimator()) return out;
  for (int n = 0; n <= c.full_window_cells(); ++n) {
    const int left = std::min(n, c.train);
    out.push_back(n == 0 ? Estimator{c.estimator} : estimator_at(c, WindowCells{left, n - left}));
  }
  return out;
}

namespace {

// limit[x] of a mean over m cells, each entry found by search(u_max, value[x],
// threshold, x): count_below from scratch, or from a guess.
template <class Search>
std::array<std::uint64_t, 256> limits_of(const DetectorConfig& c, const DomainTable& t, int m,
                                         const Search& search) {
  const double factor = mean_factor(t, static_cast<std::size_t>(m));
  const auto threshold = [&](std::uint64_t u) {
    return threshold_of(c, static_cast<double>(u) * factor);
  };
  const std::uint64_t u_max = t.fixed[255] * static_cast<std::uint64_t>(m);
  std::array<std::uint64_t, 256> limit{};
  for (std::size_t x = 0; x < 256; ++x) limit[x] = search(u_max, t.value[x], threshold, x);
  return limit;
}

}  // namespace

std::array<std::uint64_t, 256> mean_limits(const DetectorConfig& c, const DomainTable& t, int m) {
  return limits_of(c, t, m, [](std::uint64_t u_max, double v, const auto& threshold, std::size_t) {
    return count_below(u_max, v, threshold);
  });
}

std::array<std::uint64_t, 256> mean_limits_near(const DetectorConfig& c, const DomainTable& t, int m,
                                                const std::array<std::uint64_t, 256>& near, int near_m) {
  const double scale = static_cast<double>(m) / static_cast<double>(near_m);
  return limits_of(c, t, m, [&](std::uint64_t u_max, double v, const auto& threshold, std::size_t x) {
    const double guess = static_cast<double>(near[x]) * scale;
    const std::uint64_t start = guess >= static_cast<double>(u_max) ? u_max : static_cast<std::uint64_t>(guess);
    return count_below_near(u_max, v, threshold, start);
  });
}

std::array<int, 256> rank_levels(const DetectorConfig& c, const DomainTable& t) {
  std::array<int, 256> levels{};
  for (int x = 0; x < 256; ++x) {
    int q = -1;
    while (q < 255 && threshold_of(c, t.value[static_cast<std::size_t>(q + 1)]) <
                          t.value[static_cast<std::size_t>(x)])
      ++q;
    levels[static_cast<std::size_t>(x)] = q;
  }
  return levels;
}

int first_level_above(const DomainTable& t, double level) {
  int first = 256;
  for (int x = 255; x >= 0 && t.value[static_cast<std::size_t>(x)] > level; --x) first = x;
  return first;
}

int first_level_at_least(const DomainTable& t, double level) {
  int first = 256;
  for (int x = 255; x >= 0 && t.value[static_cast<std::size_t>(x)] >= level; --x) first = x;
  return first;
}

}  // namespace bfar::reference
