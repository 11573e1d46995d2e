// Row primitives that each instruction set implements in its own
// translation unit (avx2_rows.cpp, avx512_rows.cpp). They take plain
// pointers and sizes only, so no standard-library template is instantiated
// under an ISA target. The portable driver (simd_kernel.cpp) builds the
// lookup tables with the reference expressions and handles everything that
// is not a full window (range ends, maps, TM), so the masks these produce
// are bit-identical to the scalar oracle.
#pragma once

#include <cstddef>
#include <cstdint>

namespace bfar::cpu {

/// The window statistic U of CA, GO and SO on full windows.
enum class WindowStat : int { sum, max_side, min_side };

/// How limit_test_u16 decides: mask = U < limit[x], which by construction
/// equals v(x) > a * (double(U) * inv_cells) + b for the raw domain (an ISA
/// may use either form).
struct LimitTest {
  const std::uint16_t* limit = nullptr;  ///< 256 entries
  double inv_cells = 0, a = 0, b = 0;
};

/// A screen of the CA/GO/SO test by lines in the count domain (line_screen.hpp
/// builds it; docs/architecture.md, *The exactness contract*). With U the
/// window statistic of the raw counts and r_k = x - slope[k] * U in float:
///   * a cell is *kept* when r_k > keep_above[k] for every line k, and rejected
///     (mask 0, surely not a detection) otherwise;
///   * `exact` (raw domain, one line): a kept cell with r_0 > detect_above is
///     surely a detection (mask 1);
///   * every other kept cell is *undecided*: its index is returned and the
///     caller decides it with the exact integer test.
struct LineScreen {
  static constexpr int kMaxLines = 3;
  int lines = 0;  ///< 1 .. kMaxLines
  bool exact = false;
  float slope[kMaxLines] = {};
  float keep_above[kMaxLines] = {};
  float detect_above = 0;
  /// Cells with x < first_kept are rejected by a line of slope 0 (0: no such
  /// line; 256: every cell). Only when not `exact`.
  int first_kept = 0;
  /// The same lines in exact 16-bit integers, L_k = x_scale * x - u_times[k] * U:
  /// a cell is kept when L_k > int_keep_above[k] for every line k and, when
  /// `exact`, surely a detection when L_0 > int_detect_above. In the amplitude
  /// and power domains every slope is 0, 1/m or 1/(2m) (m the cells in the
  /// mean), so x_scale = 2m and u_times[k] = 2m * slope[k] (0, 1 or 2), where
  /// 2m * 255 fits an int16 (m <= 64); in the raw domain x_scale = m and
  /// u_times[0] = a, where a is whole and m * 255 * (1 + a) fits. Twice the
  /// cells per vector of the float lines, and no conversions. 0: float only.
  std::int16_t x_scale = 0;
  std::int16_t u_times[kMaxLines] = {};
  std::int16_t int_keep_above[kMaxLines] = {};
  std::int16_t int_detect_above = 0;
};

/// The room an undecided-cell list needs past its cells (the screens that
/// store whole vectors of indices: line_screen_u16, trimmed_screen_u16,
/// prefix_test_f64).
inline constexpr std::size_t kListSlack = 32;

/// Each test processes [lo, hi) in whole vectors of its width W, the last one
/// overlapping its predecessor, and returns hi — or lo when hi - lo < W, in
/// which case the caller does those cells with the reference arithmetic.
struct RowOps {
  /// p[0] = 0, p[i+1] = p[i] + x[i] (mod 2^16) for i < n. Window sums of up to
  /// 257 uint8 cells are exact as differences mod 2^16.
  void (*prefix_u16)(const std::uint8_t* x, std::size_t n, std::uint16_t* p);

  /// For i in [lo, hi) with full windows (train + guard cells exist on both
  /// sides): U(i) from p (both-side sum, or max/min of the side sums) and
  /// mask[i] = U(i) < limit[x[i]].
  std::size_t (*limit_test_u16)(const std::uint8_t* x, const std::uint16_t* p, std::size_t lo,
                                std::size_t hi, int train, int guard, WindowStat stat,
                                const LimitTest& test, std::uint8_t* mask);

  /// p[0] = 0, p[i+1] = p[i] + fixed[x[i]] (mod 2^64) for i < n: the exact
  /// fixed-point prefix sums of any domain (DomainTable::fixed, 256 entries).
  void (*prefix_u64)(const std::uint8_t* x, std::size_t n, const std::uint64_t* fixed,
                     std::uint64_t* p);

  /// The same test on exact 64-bit fixed-point prefix sums (any domain, any
  /// window: DomainTable::fixed): U(i) from p as above (differences mod
  /// 2^64) and mask[i] = U(i) < limit[x[i]] (256 entries, unsigned compare).
  std::size_t (*limit_test_u64)(const std::uint8_t* x, const std::uint64_t* p, std::size_t lo,
                                std::size_t hi, int train, int guard, WindowStat stat,
                                const std::uint64_t* limit, std::uint8_t* mask);

  /// OS by rank counting, for i in [lo, hi) with full windows (2*train <= 255).
  /// The rank-th smallest training cell is <= q[x] exactly when at least
  /// `rank` training cells are <= q[x], so
  ///   mask[i] = x[i] > never_max && #{training cells j of i : x[j] <= q[x[i]]} >= rank,
  /// where never_max is the largest x that no estimate can fall below (-1 if none).
  std::size_t (*rank_test_u8)(const std::uint8_t* x, std::size_t lo, std::size_t hi, int train,
                              int guard, int rank, const std::uint8_t* q, int never_max,
                              std::uint8_t* mask);

  /// OS by rank counting at the range ends: for i in [lo, hi), cells whose
  /// windows the row's ends (bin 0 and bin `bins`) may cut short, each with
  /// the rank of its own window, rank[i - lo] (0: too few training cells,
  /// mask 0):
  ///   mask[i] = rank[i - lo] > 0 && x[i] > never_max &&
  ///             #{training cells j of i with 0 <= j < bins : x[j] <= q[x[i]]} >= rank[i - lo].
  /// Returns hi, or lo where train + guard is more than it handles (the caller
  /// then counts cell by cell). Null where an ISA does not provide it.
  std::size_t (*rank_edge_u8)(const std::uint8_t* x, std::size_t bins, std::size_t lo,
                              std::size_t hi, int train, int guard, const std::uint8_t* rank,
                              const std::uint8_t* q, int never_max, std::uint8_t* mask);

  /// Threshold test in double on mapped values v, for i in [lo, hi) with full
  /// windows: sums of the training cells in ascending order (left side, then
  /// right side; one accumulator for sum, one per side otherwise), Z = sum *
  /// inv_cells (max/min of the side means for GO/SO), mask[i] = v[i] > a*Z + b.
  std::size_t (*direct_test_f64)(const double* v, std::size_t lo, std::size_t hi, int train,
                                 int guard, WindowStat stat, double inv_cells, double a, double b,
                                 std::uint8_t* mask);

  /// The line screen on the uint16 prefix sums of the counts (prefix_u16), for
  /// i in [lo, hi) with full windows: mask[i] = 1 for sure detections, 0
  /// otherwise; the undecided cells are appended to `undecided` (room for hi -
  /// lo + kListSlack indices: whole vectors are stored past the count;
  /// ascending, each once) and counted in `*undecided_count`. Null
  /// where an ISA does not provide it (the driver then uses limit_test_*).
  /// In the raw domain it is used only where `screen_raw` says so.
  std::size_t (*line_screen_u16)(const std::uint8_t* x, const std::uint16_t* p, std::size_t lo,
                                 std::size_t hi, int train, int guard, WindowStat stat,
                                 const LineScreen& screen, std::uint8_t* mask,
                                 std::uint32_t* undecided, std::size_t* undecided_count);

  /// The prefix sums (as prefix_u16) that line_screen_u16 reads, where an ISA
  /// takes another's screen with it (AVX-512's Avx512Screen::avx2 takes
  /// AVX2's). Null: prefix_u16.
  void (*screen_prefix_u16)(const std::uint8_t* x, std::size_t n, std::uint16_t* p);

  /// TM's screen on full windows (simd_kernel.cpp, trimmed_cells_u8), for i
  /// in [lo, hi): with total the window's exact sum from p (prefix_u64, both
  /// sides), M and m the larger of side_max and the smaller of side_min at
  /// the two sides' first cells (the extremes of each side's t cells), and
  /// L = limit[x[i]]:
  ///   * mask[i] = 0 where total - dropped[M] (0 if that is negative) >= L,
  ///   * else mask[i] = 1 where total - dropped[m] < L (modulo 2^64),
  ///   * else mask[i] = 0 and i is appended to `undecided` (ascending, each once;
  ///     room for hi - lo) and counted in `*undecided_count`.
  /// `dropped` and `limit` have 256 entries.
  std::size_t (*trimmed_screen_u64)(const std::uint8_t* x, const std::uint64_t* p,
                                    const std::uint8_t* side_max, const std::uint8_t* side_min,
                                    std::size_t lo, std::size_t hi, int train, int guard,
                                    const std::uint64_t* dropped, const std::uint64_t* limit,
                                    std::uint8_t* mask, std::uint32_t* undecided,
                                    std::size_t* undecided_count);

  /// TM's screen where fixed[x] = x (the raw domain) and every sum, trims *
  /// 255 and limit fits 16 bits: trimmed_screen_u64's tests on the uint16
  /// prefix sums p (prefix_u16), with dropped[v] there = trims * v (`trims`
  /// = lo + hi), `limit` (256 entries, each < 2^16) as 32-bit words; undecided cells appended with
  /// room for hi - lo + kListSlack (whole vectors are stored past the count).
  std::size_t (*trimmed_screen_u16)(const std::uint8_t* x, const std::uint16_t* p,
                                    const std::uint8_t* side_max, const std::uint8_t* side_min,
                                    std::size_t lo, std::size_t hi, int train, int guard,
                                    std::uint16_t trims, const std::uint32_t* limit,
                                    std::uint8_t* mask, std::uint32_t* undecided,
                                    std::size_t* undecided_count);

  /// TM's trims of the 32 consecutive cells whose windows' sides start at
  /// `left` and `right` (t cells each): for count <= kTrimLists, row k of
  /// `out` (32 bytes a row, `count` rows) holds each lane's (k+1)-th largest
  /// (largest) or smallest window cell, ties counted apart.
  void (*extreme_lists_u8)(const std::uint8_t* left, const std::uint8_t* right, std::size_t t,
                           unsigned count, bool largest, std::uint8_t* out);

  /// The extremes of every t-cell window (t >= 1): high[j] = max and low[j] =
  /// min of x[j .. j + t) for every j with j + t <= n (entries beyond are
  /// unspecified; both have room for n).
  void (*window_extremes_u8)(const std::uint8_t* x, std::size_t n, std::size_t t, std::uint8_t* high,
                             std::uint8_t* low);

  /// k-strongest's histogram: ++histogram[x[i]] for every i < n with x[i] >=
  /// low (256 entries).
  void (*histogram_at_least_u8)(const std::uint8_t* x, std::size_t n, std::uint8_t low,
                                std::uint32_t* histogram);

  /// k-strongest's mask, given its k-th value tau: mask[i] = 1 for every
  /// i < n with x[i] > tau and for the last `needed` cells (from the far end)
  /// with x[i] == tau, or all of those where there are fewer; 0 elsewhere.
  void (*mark_strongest_u8)(const std::uint8_t* x, std::size_t n, std::uint8_t tau,
                            std::size_t needed, std::uint8_t* mask);

  /// p[0] = 0, p[i+1] = p[0..i] summed in double (any order of additions) for
  /// i < n: the float rows' prefix sums.
  void (*prefix_f64)(const double* v, std::size_t n, double* p);

  /// The float rows' fast test, for i in [lo, hi) with full windows, on
  /// nonnegative mapped values v and their prefix sums p (prefix_f64), each
  /// within `prefix_error` times itself of the exact sum: the side sums
  /// as differences of p, Z and T = a Z + b as direct_test_f64 forms them,
  /// and a bound on how far that T can be from the reference's (its sums in
  /// order). A cell beyond the bound is decided (mask 1 or 0); the others are
  /// appended to `undecided` (room for hi - lo + kListSlack, ascending, each
  /// once), counted in `*undecided_count`, and left to the reference.
  std::size_t (*prefix_test_f64)(const double* v, const double* p, std::size_t lo, std::size_t hi,
                                 int train, int guard, WindowStat stat, double inv_cells, double a,
                                 double b, double prefix_error, std::uint8_t* mask,
                                 std::uint32_t* undecided, std::size_t* undecided_count);

  /// Whether the raw domain takes line_screen_u16 rather than limit_test_u16:
  /// where the ISA has no fast 256-entry lookup (AVX2). AVX-512's permutes
  /// look limit[x] up faster than the screen's float lines decide (7 % on
  /// ca-train20 and ca-train10, bench/README.md).
  bool screen_raw = false;
};

/// The most trimmed cells a side extreme_lists_u8 finds.
inline constexpr unsigned kTrimLists = 8;

/// Which line screen (amplitude and power domains) AVX-512's row ops carry.
/// Both are exact (the same masks); they differ in speed by CPU.
enum class Avx512Screen {
  wide,  ///< its own, 32 cells a step in 512-bit registers, on its own prefix sums
  avx2,  ///< AVX2's, with AVX2's prefix sums: no 512-bit instruction on that path
};

/// The row primitives of each ISA; call only where cpu_supports_*() is true.
const RowOps& avx2_row_ops();
const RowOps& avx512_row_ops(Avx512Screen screen);

/// The AVX-512 screen for this machine: BFAR_AVX512_SCREEN=512 (wide) or 256
/// (avx2) where set; otherwise wide on AMD, whose AVX-512 units (Zen 4 and
/// later) run 512-bit float work at full clock, and avx2 on Intel, where it
/// lowers the clock (measured on Skylake-SP; bench/README.md). Throws
/// BackendError for any other value of the variable.
Avx512Screen avx512_screen_for_this_cpu();

/// Run-time CPU (and OS state) support.
bool cpu_supports_avx2() noexcept;
bool cpu_supports_avx512() noexcept;  ///< AVX-512 F + BW

}  // namespace bfar::cpu
