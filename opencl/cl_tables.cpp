#include "bfar/opencl/cl_tables.hpp"

#include <algorithm>

#include "bfar/core/domain.hpp"
#include "bfar/core/estimator_tables.hpp"

namespace bfar::opencl {

std::vector<std::int32_t> per_window_size(const DetectorConfig& c) {
  const int full = c.full_window_cells();
  std::vector<std::int32_t> out(2 * static_cast<std::size_t>(full + 1), 0);
  const std::vector<Estimator> estimators = reference::estimators_by_cells(c);
  if (estimators.empty()) return out;
  for (int n = 1; n <= full; ++n) {
    const Estimator& e = estimators[static_cast<std::size_t>(n)];
    out[2 * static_cast<std::size_t>(n)] = c.estimator == EstimatorKind::os ? e.rank : e.trim_lo;
    out[2 * static_cast<std::size_t>(n) + 1] = e.trim_hi;
  }
  return out;
}

U8Tables build_u8_tables(const DetectorConfig& c) {
  const DomainTable& t = domain_table(c.domain);
  U8Tables out;
  out.per_n = per_window_size(c);
  out.q.assign(256, -1);
  if (c.detector == DetectorKind::fixed) {
    out.mode = U8Mode::level;
    out.level = reference::first_level_above(t, c.offset);
    return out;
  }
  if (c.detector == DetectorKind::kstrongest) {
    out.mode = U8Mode::kstrongest;
    out.level = reference::first_level_at_least(t, c.z_min);
    return out;
  }
  const int full = c.full_window_cells();
  out.limit.assign(static_cast<std::size_t>(full + 1) * 256, 0);
  // Window sizes whose mean can be tested: GO and SO average one side (at most
  // train cells, also when the other side is empty); CA and TM up to 2*train.
  int m_max = full;
  switch (c.estimator) {
    case EstimatorKind::os: {
      out.mode = U8Mode::os;
      const auto levels = reference::rank_levels(c, t);
      out.q.assign(levels.begin(), levels.end());
      return out;
    }
    case EstimatorKind::tm: out.mode = U8Mode::tm; break;
    case EstimatorKind::go:
    case EstimatorKind::so: m_max = c.train; [[fallthrough]];
    case EstimatorKind::ca: out.mode = U8Mode::limit; break;
  }
  // Each size searched from the largest's table (the same tables, faster).
  const auto widest = reference::mean_limits(c, t, m_max);
  for (int m = 1; m <= m_max; ++m) {
    const auto limits = m == m_max ? widest : reference::mean_limits_near(c, t, m, widest, m_max);
    std::copy(limits.begin(), limits.end(),
              out.limit.begin() + static_cast<std::ptrdiff_t>(m) * 256);
  }
  return out;
}

}  // namespace bfar::opencl
