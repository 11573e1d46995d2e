// A second, deliberately naive implementation of the detectors: per cell,
// gather the window with a direct loop, compute the estimate from scratch.
// It checks the scalar oracle itself (prefix sums, window ranges, truncation
// rules); faster backends are compared with the oracle.
#pragma once

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/scan.hpp"
#include "bfar/core/window.hpp"

namespace bfar::test {

/// 0/1 mask of the threshold detectors (bfar, cfar, fixed) on a uint8 scan.
inline std::vector<std::uint8_t> naive_mask(const ScanViewU8& scan, const DetectorConfig& c) {
  const DomainTable& t = domain_table(c.domain);
  std::vector<std::uint8_t> mask(scan.azimuths * scan.bins, 0);
  const long g = c.guard, tr = c.train, bins = static_cast<long>(scan.bins);
  for (std::size_t a = 0; a < scan.azimuths; ++a) {
    if (!scan.is_valid(a)) continue;
    const std::uint8_t* row = scan.row(a);
    for (long i = 0; i < bins; ++i) {
      const double r = scan.range_of_bin(static_cast<std::size_t>(i));
      if (r < c.min_range_m || r > c.max_range_m) continue;
      double threshold = c.offset;
      if (c.uses_estimator()) {
        std::vector<std::uint8_t> left, right;
        for (long j = i - g - tr; j < i - g; ++j)
          if (j >= 0) left.push_back(row[j]);
        for (long j = i + g + 1; j <= i + g + tr; ++j)
          if (j < bins) right.push_back(row[j]);
        const int n = static_cast<int>(left.size() + right.size());
        if (n < c.resolved_min_train_cells()) continue;
        const auto mean = [&](const std::vector<std::uint8_t>& cells, std::size_t lo,
                              std::size_t hi) {
          std::uint64_t sum = 0;
          for (std::size_t j = lo; j < hi; ++j) sum += t.fixed[cells[j]];
          return static_cast<double>(sum) * (t.unit / static_cast<double>(hi - lo));
        };
        std::vector<std::uint8_t> all = left;
        all.insert(all.end(), right.begin(), right.end());
        std::sort(all.begin(), all.end());
        double z = 0;
        switch (c.estimator) {
          case EstimatorKind::ca: z = mean(all, 0, all.size()); break;
          case EstimatorKind::go:
          case EstimatorKind::so:
            if (left.empty() || right.empty()) {
              z = mean(all, 0, all.size());
            } else {
              const double l = mean(left, 0, left.size()), rr = mean(right, 0, right.size());
              z = c.estimator == EstimatorKind::go ? std::max(l, rr) : std::min(l, rr);
            }
            break;
          case EstimatorKind::os:
            z = t.value[all[effective_rank(c.resolved_rank(), 2 * c.train, n) - 1]];
            break;
          case EstimatorKind::tm: {
            const int lo = effective_trim(c.trim_lo, 2 * c.train, n);
            const int hi = effective_trim(c.trim_hi, 2 * c.train, n);
            z = mean(all, lo, all.size() - hi);
            break;
          }
        }
        threshold = c.detector == DetectorKind::cfar ? c.scale * z : c.scale * z + c.offset;
      }
      if (t.value[row[i]] > threshold) mask[a * scan.bins + i] = 1;
    }
  }
  return mask;
}

}  // namespace bfar::test
