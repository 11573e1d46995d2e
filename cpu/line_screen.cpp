#include "bfar/cpu/line_screen.hpp"

#include <algorithm>
#include <cmath>

namespace bfar::cpu {
namespace {

// A margin far above the float error of r = x - slope * U (at most 2^-22 of
// 255 + slope * U_max + |c|, with slope * U_max <= 255 * a): cells within it
// of a line are never decided in float.
float margin(double a, double c) { return static_cast<float>(std::ldexp(256.0 + 255.0 * a + std::abs(c), -18)); }

// d of v = 10^(x/d) (domain.hpp).
double decade_counts(Domain domain) { return domain == Domain::power ? 20.0 : 40.0; }

}  // namespace

std::optional<LineScreen> make_line_screen(const DetectorConfig& c, const DomainTable& t,
                                           int cells_in_mean) {
  const double m = static_cast<double>(cells_in_mean);
  const double a = c.scale;
  const double b = c.detector == DetectorKind::cfar ? 0.0 : c.offset;
  LineScreen s;
  if (c.domain == Domain::raw) {
    // T = a * (U / m) + b in double differs from the real line by far less
    // than the margin; x - T beyond it has the sign of x - T.
    const float delta = margin(a, b);
    s.lines = 1;
    s.exact = true;
    s.slope[0] = static_cast<float>(a / m);
    s.keep_above[0] = static_cast<float>(b) - delta;
    s.detect_above = static_cast<float>(b) + delta;
    // With a whole a, L = m x - a U is an integer and x > T iff L > m b:
    // where m b is (within 1e-6 of) a whole N, a cell with L = N sits on the
    // threshold and is undecided, L > N surely detects and L < N surely not;
    // otherwise L > floor(m b) decides alone. Either way x is at least
    // 1e-6 / m from T, far beyond the double reference's rounding.
    const double mb = m * b, whole = std::round(mb);
    if (a >= 0.0 && a == std::round(a) && m * 255.0 * (1.0 + a) <= 32767.0 && std::abs(mb) < 30000.0) {
      const bool on_whole = std::abs(mb - whole) < 1e-6;
      const double detect_above = on_whole ? whole : std::floor(mb);
      s.x_scale = static_cast<std::int16_t>(cells_in_mean);
      s.u_times[0] = static_cast<std::int16_t>(a);
      s.int_detect_above = static_cast<std::int16_t>(detect_above);
      s.int_keep_above[0] = static_cast<std::int16_t>(on_whole ? detect_above - 1.0 : detect_above);
    }
    return s;
  }
  if (b < 0.0) return std::nullopt;
  // value[x] is 10^(x/d) within a relative eps (fixed-point rounding and
  // pow's error), and the reference's Z and T round down by at most a few
  // 2^-53. So a detection has 10^(x/d) > A 10^(y/d) + B, y = U / m the mean
  // count, by AM >= GM (the mean of 10^(x_j/d) is at least 10^(mean x_j / d);
  // for GO/SO each side's mean is, and max/min keep the order):
  //   x > F(y) = d log10(A 10^(y/d) + B).
  // F is convex in y, so its asymptotes and tangents lie below it.
  const double eps = std::ldexp(1.0, -(t.frac_bits + 1)) + std::ldexp(1.0, -46);
  const double A = a * (1.0 - 3.0 * eps - std::ldexp(1.0, -48));
  const double B = b * (1.0 - 2.0 * eps - std::ldexp(1.0, -48));
  const double d = decade_counts(c.domain);
  // The integer lines (row_ops.hpp): 2m x - 2 slope U > 2m (at - margin),
  // rounded down on the right, keep every cell the real line keeps; the
  // margin only widens the band. |2m x - 2 slope U| <= 2m * 255.
  const bool integral = 2.0 * m * 255.0 <= 32767.0;
  if (integral) s.x_scale = static_cast<std::int16_t>(2 * cells_in_mean);
  const auto add = [&](double slope, double at) {
    const int k = s.lines++;
    s.slope[k] = static_cast<float>(slope / m);
    s.keep_above[k] = static_cast<float>(at) - margin(1.0, at);
    if (integral) {
      const double scaled = std::floor(2.0 * m * (at - static_cast<double>(margin(1.0, at))));
      s.u_times[k] = static_cast<std::int16_t>(2.0 * slope);
      s.int_keep_above[k] = static_cast<std::int16_t>(std::clamp(scaled, -32768.0, 32767.0));
    }
  };
  if (B > 0.0) {  // F >= d log10 B: x must exceed the line's float value
    add(0.0, d * std::log10(B));
    const float floor_kept = std::floor(s.keep_above[s.lines - 1]);
    s.first_kept = floor_kept < 0.0f ? 0 : floor_kept > 255.0f ? 256 : static_cast<int>(floor_kept) + 1;
  }
  if (A > 0.0) add(1.0, d * std::log10(A));   // F >= y + d log10 A
  if (A > 0.0 && B > 0.0) {                   // the tangent where A 10^(y/d) = B, slope 1/2
    const double y0 = d * std::log10(B / A);
    add(0.5, d * std::log10(2.0 * B) - 0.5 * y0);
  }
  if (s.lines == 0) return std::nullopt;
  return s;
}

}  // namespace bfar::cpu
