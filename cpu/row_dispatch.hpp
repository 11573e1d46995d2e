// Run-time row-op settings turned into template arguments, shared by the ISA
// translation units (avx2_rows.cpp, avx512_rows.cpp) so that each keeps only
// its kernels, and by the portable driver (simd_kernel.cpp). Nothing here is
// compiled on its own: each function template is instantiated with a file's
// own lambda, a type local to that file, so no code compiled for one ISA can
// be linked into another (row_ops.hpp).
#pragma once

#include "bfar/cpu/row_ops.hpp"

namespace bfar::cpu {

/// A window statistic as a type: `decltype(tag)::value` is a constant expression.
template <WindowStat S>
struct StatTag {
  static constexpr WindowStat value = S;
};

/// f(StatTag<stat>{}).
template <class F>
inline auto with_stat(WindowStat stat, F f) {
  switch (stat) {
    case WindowStat::max_side: return f(StatTag<WindowStat::max_side>{});
    case WindowStat::min_side: return f(StatTag<WindowStat::min_side>{});
    case WindowStat::sum: break;
  }
  return f(StatTag<WindowStat::sum>{});
}

/// The line screen's shape as template arguments: f(StatTag, LinesTag) with
/// `decltype(lines)::value` the number of lines, `decltype(lines)::exact`
/// whether the one line decides detections (the raw domain) and
/// `decltype(lines)::integral` whether the lines are evaluated on integers
/// (LineScreen::x_scale).
template <int N, bool E, bool I = false>
struct LinesTag {
  static constexpr int value = N;
  static constexpr bool exact = E;
  static constexpr bool integral = I;
};

template <class F>
inline auto with_screen(WindowStat stat, const LineScreen& screen, F f) {
  return with_stat(stat, [&](auto s) {
    if (screen.exact) {
      if (screen.x_scale != 0) return f(s, LinesTag<1, true, true>{});
      return f(s, LinesTag<1, true>{});
    }
    if (screen.x_scale != 0) {
      switch (screen.lines) {
        case 1: return f(s, LinesTag<1, false, true>{});
        case 2: return f(s, LinesTag<2, false, true>{});
        default: break;
      }
      return f(s, LinesTag<3, false, true>{});
    }
    switch (screen.lines) {
      case 1: return f(s, LinesTag<1, false>{});
      case 2: return f(s, LinesTag<2, false>{});
      default: break;
    }
    return f(s, LinesTag<3, false>{});
  });
}

/// prefix_test_f64's error bound (row_ops.hpp): with u = 2^-53, nonnegative
/// values and every prefix sum up to a window's far end within E = k P_end
/// of exact (k = `prefix_error`, P_end that end's prefix sum), the side sums
/// from differences are within 2E + u (L + 2E) of exact and the reference's
/// sums in order within (number of cells) u of exact, so the two T differ by
/// at most
///   delta = relative (|L| + |R|) + per_end P_end + threshold_relative |T| + tiny,
/// each coefficient here twice what that first-order argument needs (GO and
/// SO differ by at most one side's error, which CA's bound covers).
struct FloatBound {
  double relative, per_end, threshold_relative, tiny;
  FloatBound(int train, double inv_cells, double a, double prefix_error) {
    constexpr double u = 0x1p-53;
    const double scale = (a < 0 ? -a : a) * inv_cells;
    relative = 2.0 * scale * (2.0 * train + 10.0) * u;
    per_end = 1.01 * prefix_error * (4.0 * relative + 8.0 * scale);
    threshold_relative = 8.0 * u;
    tiny = 0x1p-1000;
  }
};

}  // namespace bfar::cpu
