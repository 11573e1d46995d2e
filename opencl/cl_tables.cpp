#include "bfar/opencl/cl_tables.hpp"

#include <algorithm>

#include "bfar/core/reference_rows.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar::opencl {

using reference::count_below;

std::vector<std::int32_t> per_window_size(const DetectorConfig& c) {
  const int full = c.full_window_cells();
  std::vector<std::int32_t> out(2 * static_cast<std::size_t>(full + 1), 0);
  if (!c.uses_estimator()) return out;
  for (int n = 1; n <= full; ++n) {
    // Which side holds the cells does not matter: ranks and trims depend on n only.
    const int left = std::min(n, c.train);
    const Estimator e = estimator_at(c, WindowCells{left, n - left});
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
    for (int x = 255; x >= 0 && t.value[x] > c.offset; --x) out.level = x;
    return out;
  }
  if (c.detector == DetectorKind::kstrongest) {
    out.mode = U8Mode::kstrongest;
    for (int x = 255; x >= 0 && t.value[x] >= c.z_min; --x) out.level = x;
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
      // T(value[y]) is nondecreasing in y: detection iff the rank-th smallest cell <= q[x].
      for (int x = 0; x < 256; ++x) {
        int q = -1;
        while (q < 255 && reference::threshold_of(c, t.value[q + 1]) < t.value[x]) ++q;
        out.q[static_cast<std::size_t>(x)] = q;
      }
      return out;
    }
    case EstimatorKind::tm: out.mode = U8Mode::tm; break;
    case EstimatorKind::go:
    case EstimatorKind::so: m_max = c.train; [[fallthrough]];
    case EstimatorKind::ca: out.mode = U8Mode::limit; break;
  }
  for (int m = 1; m <= m_max; ++m) {
    const double factor = reference::mean_factor(t, static_cast<std::size_t>(m));
    const auto threshold = [&](std::uint64_t u) {
      return reference::threshold_of(c, static_cast<double>(u) * factor);
    };
    const std::uint64_t u_max = t.fixed[255] * static_cast<std::uint64_t>(m);
    for (int x = 0; x < 256; ++x)
      out.limit[static_cast<std::size_t>(m) * 256 + static_cast<std::size_t>(x)] =
          count_below(u_max, t.value[x], threshold);
  }
  return out;
}

}  // namespace bfar::opencl
