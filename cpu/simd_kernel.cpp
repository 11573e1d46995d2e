// The portable driver of the vectorized backends. It is compiled for the
// baseline ISA; the per-ISA row primitives (row_ops.hpp) do the full-window
// cells, and this file does everything else with the reference arithmetic
// of core/reference_rows.hpp, so uint8 masks are bit-identical to the
// scalar oracle:
//   * lookup tables (limit[x], q[x]) from core/estimator_tables.hpp, built
//     by evaluating the reference threshold expression, which is monotone in
//     the window statistic;
//   * cells whose window is truncated (the range ends; TM's with the row
//     ops' trim lists where they fit) and the vector tails;
//   * everything when the threshold or noise maps are requested.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "bfar/cpu/row_dispatch.hpp"
#include "bfar/cpu/row_ops.hpp"
#include "bfar/cpu/cpu_backends.hpp"
#include "bfar/cpu/line_screen.hpp"
#include "bfar/cpu/trimmed_sums.hpp"
#include "bfar/core/estimator_tables.hpp"
#include "bfar/core/vector_loops.hpp"
#include "bfar/core/reference_rows.hpp"

namespace bfar::cpu {
namespace {

using reference::RowF32;
using reference::RowU8;
using reference::RowU8Direct;

// The cells the line screen left undecided (full windows), with the exact
// test: the fixed-point window sums against the limit table. Undecided cells
// cluster (around targets), so each cell's side sums are moved from the
// previous cell's when that is closer than a window; modular uint64 sums stay
// exact whatever the order of additions (domain.hpp). `cells` ascending,
// `fixed` DomainTable::fixed, `limit` the full window's mean_limits. A free
// function on plain values, so that its loop keeps them in registers
// (inlined into the kernel's row loop, GCC kept the counters on the stack).
template <WindowStat Stat>
[[gnu::noinline]] void exact_cells(const std::uint8_t* x, const std::uint32_t* cells, std::size_t n,
                                   std::size_t t, std::size_t g, const std::uint64_t* fixed,
                                   const std::uint64_t* limit, std::uint8_t* mask) {
  const auto side = [&](std::size_t begin) {  // sum of fixed[x[j]], j in [begin, begin + t)
    std::uint64_t sum = 0;
    for (std::size_t j = begin; j < begin + t; ++j) sum += fixed[x[j]];
    return sum;
  };
  std::size_t at = 0;  // the cell the sums belong to (none yet: k == 0)
  std::uint64_t left = 0, right = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = cells[k];
    if (k > 0 && i - at < t) {
      for (std::size_t j = at; j < i; ++j) {  // both windows move one cell right per step
        left += fixed[x[j - g]] - fixed[x[j - g - t]];
        right += fixed[x[j + g + t + 1]] - fixed[x[j + g + 1]];
      }
    } else {
      left = side(i - g - t);
      right = side(i + g + 1);
    }
    at = i;
    std::uint64_t u;
    if constexpr (Stat == WindowStat::sum) u = left + right;
    else if constexpr (Stat == WindowStat::max_side) u = std::max(left, right);
    else u = std::min(left, right);
    mask[i] = u < limit[x[i]];
  }
}

// How a uint8 scan's full-window cells are evaluated.
enum class U8Path { lines, limit16, limit64, rank8, trimmed, reference, level, kstrongest };

class SimdKernel final : public Kernel {
 public:
  SimdKernel(const DetectorConfig& config, const RowOps& ops)
      : c_(config),
        ops_(ops),
        table_(domain_table(config.domain)),
        estimators_(reference::estimators_by_cells(config)) {
    choose_u8_path();
  }

  void run(const ScanViewU8& scan, const OutputRequest& request, Detections& out) override {
    out.reset(scan.azimuths, scan.bins, request);
    const auto [g0, g1] = reference::gate_bins(scan, c_);
    const bool maps = request.threshold || request.noise;
    row_mask_.resize(scan.bins);
    for (std::size_t a = 0; a < scan.azimuths; ++a) {
      if (!scan.is_valid(a) || g0 >= g1) continue;
      // Every cell of the gate is written (0 or 1), so the scratch row needs no clearing.
      std::uint8_t* mask = request.mask ? out.mask.data() + a * scan.bins : row_mask_.data();
      const std::uint8_t* x = scan.row(a);
      listed_ = {};
      if (maps) reference_row_u8(x, scan.bins, g0, g1, a, mask, out);
      else fast_row_u8(x, scan.bins, g0, g1, mask);
      emit(a, x, g0, g1, mask, out);
    }
  }

  void run(const ScanViewF32& scan, const OutputRequest& request, Detections& out) override {
    out.reset(scan.azimuths, scan.bins, request);
    const auto [g0, g1] = reference::gate_bins(scan, c_);
    const bool maps = request.threshold || request.noise;
    row_mask_.resize(scan.bins);
    RowF32 row(c_.domain, mapped_);
    for (std::size_t a = 0; a < scan.azimuths; ++a) {
      if (!scan.is_valid(a) || g0 >= g1) continue;
      std::uint8_t* mask = request.mask ? out.mask.data() + a * scan.bins : row_mask_.data();
      listed_ = {};
      row.load(scan.row(a), scan.bins);
      row_f32(row, scan.bins, g0, g1, maps, a, mask, out);
      emit(a, scan.row(a), g0, g1, mask, out);
    }
  }

 private:
  // ---- set-up ------------------------------------------------------------

  void choose_u8_path() {
    const bool small_window = 2 * c_.train <= 254;
    // The full-window estimate of CA averages 2*train cells; GO and SO one side's train cells.
    cells_in_mean_ = c_.estimator == EstimatorKind::ca ? 2 * c_.train : c_.train;
    // c_m of every window size, so the cells at the range ends divide nothing.
    factors_.assign(static_cast<std::size_t>(c_.full_window_cells()) + 1, 0.0);
    for (std::size_t m = 1; m < factors_.size(); ++m) factors_[m] = reference::mean_factor(table_, m);
    switch (c_.detector) {
      case DetectorKind::fixed: u8_path_ = U8Path::level; break;
      case DetectorKind::kstrongest: u8_path_ = U8Path::kstrongest; break;
      case DetectorKind::bfar:
      case DetectorKind::cfar:
        if (c_.estimator == EstimatorKind::tm) u8_path_ = U8Path::trimmed;
        else if (c_.estimator == EstimatorKind::os) u8_path_ = small_window ? U8Path::rank8 : U8Path::reference;
        else if (small_window && ops_.line_screen_u16 != nullptr &&
                 (c_.domain != Domain::raw || ops_.screen_raw) &&
                 (screen_ = make_line_screen(c_, table_, cells_in_mean_)))
          u8_path_ = U8Path::lines;
        else if (c_.domain == Domain::raw && small_window) u8_path_ = U8Path::limit16;
        else u8_path_ = U8Path::limit64;
        break;
    }
    stat_ = c_.estimator == EstimatorKind::go   ? WindowStat::max_side
            : c_.estimator == EstimatorKind::so ? WindowStat::min_side
                                                : WindowStat::sum;
    const double factor = reference::mean_factor(table_, static_cast<std::size_t>(cells_in_mean_));
    switch (u8_path_) {
      case U8Path::limit16: {
        // Raw domain: fixed[x] = x, so the uint16 sums of the row ops are the exact sums.
        const auto limits = reference::mean_limits(c_, table_, cells_in_mean_);
        for (int x = 0; x < 256; ++x) limit16_[x] = static_cast<std::uint16_t>(limits[x]);
        limit_test_ = {limit16_.data(), factor, c_.scale,
                       c_.detector == DetectorKind::cfar ? 0.0 : c_.offset};
        break;
      }
      case U8Path::lines:  // the undecided cells take the exact test
      case U8Path::limit64:
        limit64_ = reference::mean_limits(c_, table_, cells_in_mean_);
        break;
      case U8Path::rank8: {
        // Detection iff v(x) > T(v(x_k)), iff x_k <= q[x] (estimator_tables.hpp);
        // when there is no such q, x <= never_max_.
        const Estimator& full = estimators_.back();
        rank_ = full.rank;
        never_max_ = -1;
        const auto levels = reference::rank_levels(c_, table_);
        for (int x = 0; x < 256; ++x) {
          const int q = levels[x];
          if (q < 0) never_max_ = x;
          q_[x] = static_cast<std::uint8_t>(std::max(q, 0));
        }
        break;
      }
      case U8Path::level:
        level_min_ = reference::first_level_above(table_, c_.offset);  // smallest x with v(x) > b
        break;
      case U8Path::kstrongest:
        kstrongest_lowest_ = reference::first_level_at_least(table_, c_.z_min);
        break;
      case U8Path::trimmed: {  // full windows: the limits of a mean over the cells the trims keep
        const Estimator& full = estimators_.back();
        limit64_ = reference::mean_limits(c_, table_, c_.full_window_cells() - full.trim_lo - full.trim_hi);
        const auto dropped = static_cast<std::uint64_t>(full.trim_lo + full.trim_hi);
        for (std::size_t v = 0; v < 256; ++v) dropped_fixed_[v] = dropped * table_.fixed[v];
        // Raw domain (fixed[x] = x) with windows of at most 254 cells: every
        // total, trims * 255 and limit (<= kept * 255 + 1) fits 16 bits.
        trimmed16_ = c_.domain == Domain::raw && small_window && ops_.trimmed_screen_u16 != nullptr;
        if (trimmed16_)
          for (std::size_t v = 0; v < 256; ++v) limit32_[v] = static_cast<std::uint32_t>(limit64_[v]);
        // The trims' lists: for the full windows, and for the range ends where
        // every window size's trims fit them.
        const auto fits = [](const Estimator& e) {
          return e.trim_lo <= static_cast<int>(kTrimLists) && e.trim_hi <= static_cast<int>(kTrimLists);
        };
        full_lists_ = ops_.extreme_lists_u8 != nullptr && fits(full);
        edge_lists_ = ops_.extreme_lists_u8 != nullptr && std::all_of(estimators_.begin(), estimators_.end(), fits);
        break;
      }
      case U8Path::reference: break;
    }
  }

  // ---- uint8 rows ------------------------------------------------------------

  void fast_row_u8(const std::uint8_t* x, std::size_t bins, std::size_t g0, std::size_t g1,
                   std::uint8_t* mask) {
    switch (u8_path_) {
      case U8Path::level:
        for (std::size_t i = g0; i < g1; ++i) mask[i] = x[i] >= level_min_;
        return;
      case U8Path::kstrongest:
        kstrongest_u8(x, g0, g1, mask);
        return;
      case U8Path::reference:
        reference_cells_u8(x, bins, g0, g1, mask);
        return;
      default: break;
    }
    // Full windows: [reach, bins - reach) within the gate.
    const std::size_t reach = static_cast<std::size_t>(c_.train + c_.guard);
    const std::size_t f0 = std::max(g0, reach);
    const std::size_t f1 = bins > reach ? std::min(g1, bins - reach) : 0;
    if (f0 >= f1) {
      reference_cells_u8(x, bins, g0, g1, mask);
      return;
    }
    // Cells with truncated windows, then the full windows, then what the
    // vectors left (nothing, unless the region is narrower than a vector).
    if (u8_path_ == U8Path::limit16 || u8_path_ == U8Path::lines) {
      p16_.resize(bins + 1);
      const auto prefix = u8_path_ == U8Path::lines && ops_.screen_prefix_u16 != nullptr
                              ? ops_.screen_prefix_u16
                              : ops_.prefix_u16;
      prefix(x, bins, p16_.data());
    } else if (u8_path_ == U8Path::trimmed) {  // TM's totals, the range ends' too (window_total)
      if (trimmed16_) {
        p16_.resize(bins + 1);
        ops_.prefix_u16(x, bins, p16_.data());
      } else {
        p64_.resize(bins + 1);
        ops_.prefix_u64(x, bins, table_.fixed.data(), p64_.data());
      }
    }
    edge_cells_u8(x, bins, g0, f0, mask);
    std::size_t done = f0;
    switch (u8_path_) {
      case U8Path::limit16:
        done = ops_.limit_test_u16(x, p16_.data(), f0, f1, c_.train, c_.guard, stat_, limit_test_,
                                   mask);
        break;
      case U8Path::lines: {
        undecided_.resize(bins + kListSlack);
        std::size_t open = 0;
        done = ops_.line_screen_u16(x, p16_.data(), f0, f1, c_.train, c_.guard, stat_, *screen_,
                                    mask, undecided_.data(), &open);
        exact_cells_u8(x, undecided_.data(), open, mask);
        if (!screen_->exact) listed_ = {f0, done, open};
        break;
      }
      case U8Path::rank8:
        done = ops_.rank_test_u8(x, f0, f1, c_.train, c_.guard, rank_, q_.data(), never_max_, mask);
        break;
      case U8Path::trimmed:
        done = trimmed_cells_u8(x, bins, f0, f1, mask);
        break;
      case U8Path::limit64:
        done = limit64_row(x, bins, f0, f1, mask);
        break;
      default: break;
    }
    edge_cells_u8(x, bins, done, f1, mask);
    edge_cells_u8(x, bins, f1, g1, mask);
  }

  void edge_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin, std::size_t end,
                     std::uint8_t* mask) {
    const bool raw_prefix = u8_path_ == U8Path::limit16 ||
                            (u8_path_ == U8Path::lines && c_.domain == Domain::raw);
    if (u8_path_ == U8Path::rank8) rank_edge_cells_u8(x, bins, begin, end, mask);
    else if (u8_path_ == U8Path::trimmed) trimmed_edge_cells_u8(x, bins, begin, end, mask);
    else if (raw_prefix) prefix_cells_u16(x, bins, begin, end, mask);
    else if (u8_path_ == U8Path::lines) local_sum_cells_u8(x, bins, begin, end, mask);
    else reference_cells_u8(x, bins, begin, end, mask);
  }

  // CA/GO/SO cell by cell from exact window sums sum(begin, end) of the
  // fixed-point values: the same integer sums and the same double expression
  // as reference::estimate.
  template <class Sum>
  void sum_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin, std::size_t end,
                    std::uint8_t* mask, const Sum& sum) const {
    const int min_cells = c_.resolved_min_train_cells();
    const auto mean = [this](std::uint64_t u, std::size_t m) {
      return static_cast<double>(u) * factors_[m];  // reference::mean_factor(table_, m)
    };
    for (std::size_t i = begin; i < end; ++i) {
      const WindowRanges w = window_ranges(i, bins, c_.train, c_.guard);
      const WindowCells cells = w.cells();
      mask[i] = 0;
      if (cells.total() < min_cells) continue;
      const std::uint64_t left = sum(w.left_begin, w.left_end);
      const std::uint64_t right = sum(w.right_begin, w.right_end);
      double z;
      if (c_.estimator == EstimatorKind::ca || cells.left == 0 || cells.right == 0) {
        z = mean(left + right, static_cast<std::size_t>(cells.total()));
      } else {
        const double l = mean(left, static_cast<std::size_t>(cells.left));
        const double r = mean(right, static_cast<std::size_t>(cells.right));
        z = c_.estimator == EstimatorKind::go ? std::max(l, r) : std::min(l, r);
      }
      mask[i] = table_.value[x[i]] > reference::threshold_of(c_, z);
    }
  }

  // Raw domain: the sums from the uint16 prefix sums of the row.
  void prefix_cells_u16(const std::uint8_t* x, std::size_t bins, std::size_t begin,
                        std::size_t end, std::uint8_t* mask) const {
    const std::uint16_t* p = p16_.data();
    sum_cells_u8(x, bins, begin, end, mask, [p](std::size_t b, std::size_t e) {
      return std::uint64_t{static_cast<std::uint16_t>(p[e] - p[b])};
    });
  }

  // Any domain: the sums from uint64 prefix sums of just the bins these
  // cells' windows reach (the range ends are a few windows long).
  void local_sum_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin,
                          std::size_t end, std::uint8_t* mask) {
    if (begin >= end) return;
    const std::size_t reach = static_cast<std::size_t>(c_.train + c_.guard);
    const std::size_t lo = begin > reach ? begin - reach : 0, hi = std::min(bins, end + reach + 1);
    p64_.resize(hi - lo + 1);
    p64_[0] = 0;
    for (std::size_t j = lo; j < hi; ++j) p64_[j - lo + 1] = p64_[j - lo] + table_.fixed[x[j]];
    const std::uint64_t* p = p64_.data();
    sum_cells_u8(x, bins, begin, end, mask,
                 [p, lo](std::size_t b, std::size_t e) { return p[e - lo] - p[b - lo]; });
  }

  // The cells the line screen left undecided (full windows), with the exact
  // test (exact_cells, above the class).
  void exact_cells_u8(const std::uint8_t* x, const std::uint32_t* cells, std::size_t n,
                      std::uint8_t* mask) const {
    with_stat(stat_, [&](auto stat) {
      exact_cells<decltype(stat)::value>(x, cells, n, static_cast<std::size_t>(c_.train),
                                         static_cast<std::size_t>(c_.guard), table_.fixed.data(),
                                         limit64_.data(), mask);
    });
  }

  // OS at the range ends with the ISA's vectors where it has them, each cell
  // with its own window's rank; cell by cell otherwise.
  void rank_edge_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin,
                          std::size_t end, std::uint8_t* mask) {
    if (begin >= end) return;
    const std::uint8_t* ranks = ops_.rank_edge_u8 ? edge_ranks(bins, begin, end) : nullptr;
    if (ranks == nullptr || ops_.rank_edge_u8(x, bins, begin, end, c_.train, c_.guard, ranks,
                                              q_.data(), never_max_, mask) != end)
      rank_cells_u8(x, bins, begin, end, mask);
  }

  // The rank of the window of each cell of [begin, end) when those cells lie
  // within a window's reach of one end of the row, 0 where the window has too
  // few training cells; null for cells in between. The same for every row of
  // a scan width, so built once per width: bins [0, reach), then
  // [bins - reach, bins). Only where the row has full windows (bins > 2 reach).
  const std::uint8_t* edge_ranks(std::size_t bins, std::size_t begin, std::size_t end) {
    const std::size_t reach = static_cast<std::size_t>(c_.train + c_.guard);
    if (edge_rank_bins_ != bins) {
      const int min_cells = c_.resolved_min_train_cells();
      edge_rank_.resize(2 * reach);
      for (std::size_t k = 0; k < 2 * reach; ++k) {
        const std::size_t i = k < reach ? k : bins - 2 * reach + k;
        edge_rank_[k] = static_cast<std::uint8_t>(
            rank_of_window(window_ranges(i, bins, c_.train, c_.guard).cells().total(), min_cells));
      }
      edge_rank_bins_ = bins;
    }
    if (end <= reach) return edge_rank_.data() + begin;
    if (begin >= bins - reach) return edge_rank_.data() + reach + (begin - (bins - reach));
    return nullptr;
  }

  // OS by rank counting, cell by cell: the k-th smallest of the window is
  // <= q[x] iff at least k cells are (see choose_u8_path), with the rank of
  // the truncated window.
  void rank_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin, std::size_t end,
                     std::uint8_t* mask) const {
    const int min_cells = c_.resolved_min_train_cells();
    for (std::size_t i = begin; i < end; ++i) {
      const WindowRanges w = window_ranges(i, bins, c_.train, c_.guard);
      const int rank = rank_of_window(w.cells().total(), min_cells);
      mask[i] = 0;
      if (rank == 0 || x[i] <= never_max_) continue;
      const std::uint8_t level = q_[x[i]];
      int count = 0;
      for (std::size_t j = w.left_begin; j < w.left_end; ++j) count += x[j] <= level;
      for (std::size_t j = w.right_begin; j < w.right_end; ++j) count += x[j] <= level;
      mask[i] = count >= rank;
    }
  }

  // OS: the rank of a window of n training cells, 0 when n is below
  // min_cells (no estimate; ranks are validated to be >= 1).
  int rank_of_window(int n, int min_cells) const {
    return n < min_cells ? 0 : estimators_[static_cast<std::size_t>(n)].rank;
  }

  // TM on full windows [f0, f1). The reference adds the fixed-point values
  // of the sorted window's middle; that integer S is the window's total less
  // its lo smallest and hi largest cells, so it lies between total minus
  // (lo + hi) times the window's largest value and total minus (lo + hi)
  // times its smallest. T is nondecreasing in S: a cell at or below T of the
  // lower bound is surely not a detection, one above T of the upper bound
  // surely is. Totals come from exact prefix sums (p16_ or p64_, built by
  // fast_row_u8) and the extremes from
  // sliding windows, so that screen reads no histogram; only the cells in
  // between (a few %, near their threshold) get S itself (trimmed_sums.hpp).
  // The tests compare S with limit64_[x] (estimator_tables.hpp: the count of
  // sums whose threshold lies below the cell, for the cells the trims keep).
  std::size_t trimmed_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t f0,
                               std::size_t f1, std::uint8_t* mask) {
    const std::size_t t = static_cast<std::size_t>(c_.train), g = static_cast<std::size_t>(c_.guard);
    const Estimator& full = estimators_[2 * t];
    const auto lo = static_cast<std::uint32_t>(full.trim_lo), hi = static_cast<std::uint32_t>(full.trim_hi);
    if (static_cast<int>(2 * t) < c_.resolved_min_train_cells()) {
      std::fill(mask + f0, mask + f1, std::uint8_t{0});
      return f1;
    }
    // Extremes of every t-cell side window [j, j + t).
    side_max_.resize(bins);
    side_min_.resize(bins);
    ops_.window_extremes_u8(x, bins, t, side_max_.data(), side_min_.data());
    undecided_.resize(bins + kListSlack);
    std::size_t open = 0, i;
    if (trimmed16_) {
      i = ops_.trimmed_screen_u16(x, p16_.data(), side_max_.data(), side_min_.data(), f0, f1, c_.train,
                                  c_.guard, static_cast<std::uint16_t>(lo + hi), limit32_.data(), mask,
                                  undecided_.data(), &open);
    } else {
      i = ops_.trimmed_screen_u64(x, p64_.data(), side_max_.data(), side_min_.data(), f0, f1, c_.train,
                                  c_.guard, dropped_fixed_.data(), limit64_.data(), mask,
                                  undecided_.data(), &open);
    }
    if (full_lists_ && f1 - f0 >= 32)
      trimmed_listed_u8(x, f1, undecided_.data(), open, lo, hi, mask);
    else
      trimmed_undecided_u8(x, undecided_.data(), open, lo, hi, mask);
    for (; i < f1; ++i) {  // a region narrower than the ISA's vector
      const std::size_t left = i - g - t, right = i + g + 1;
      const std::uint64_t total = window_total(left, left + t, right, right + t);
      const std::uint64_t most = dropped_fixed_[std::max(side_max_[left], side_max_[right])];
      const std::uint64_t least = dropped_fixed_[std::min(side_min_[left], side_min_[right])];
      const std::uint64_t limit = limit64_[x[i]];  // a detection iff S < limit
      if ((total > most ? total - most : 0) >= limit) {
        mask[i] = 0;
      } else if (total - least < limit) {
        mask[i] = 1;
      } else {
        mask[i] = trimmed_({x + left, t}, {x + right, t}, lo, hi) < limit;
      }
    }
    return f1;
  }

  // The screen's undecided TM cells (ascending, full windows in [., f1),
  // f1 - 32 at least the first full window) where the trims are at most
  // kTrimLists a side: S as the total less the trims, which the ISA's
  // extreme_lists_u8 finds for the 32 cells from each undecided cell not yet
  // covered (moved back to end at f1), all lanes at once.
  void trimmed_listed_u8(const std::uint8_t* x, std::size_t f1, const std::uint32_t* cells, std::size_t n,
                         std::uint32_t lo, std::uint32_t hi, std::uint8_t* mask) {
    const std::size_t t = static_cast<std::size_t>(c_.train), g = static_cast<std::size_t>(c_.guard);
    for (std::size_t k = 0; k < n;) {
      const std::size_t c0 = std::min<std::size_t>(cells[k], f1 - 32);
      fill_trim_lists(x + c0 - g - t, x + c0 - g - t, lo, hi);
      for (; k < n && cells[k] < c0 + 32; ++k) {
        const std::size_t c = cells[k];
        const std::uint64_t total = window_total(c - g - t, c - g, c + g + 1, c + g + 1 + t);
        mask[c] = less_trims(total, c - c0, lo, hi, lo) < limit64_[x[c]];
      }
    }
  }

  // trim_lists_ rows [0, lo): the lo smallest, rows [lo, lo + hi): the hi
  // largest window cells of each of 32 consecutive cells, whose left sides
  // start at `low` (for the smallest) and `high` (for the largest): the same
  // bins, but the range ends read copies with different pads.
  void fill_trim_lists(const std::uint8_t* low, const std::uint8_t* high, std::uint32_t lo, std::uint32_t hi) {
    const std::size_t t = static_cast<std::size_t>(c_.train);
    const std::size_t to_right = t + 2 * static_cast<std::size_t>(c_.guard) + 1;  // left side to right side
    if (lo > 0) ops_.extreme_lists_u8(low, low + to_right, t, lo, false, trim_lists_.data());
    if (hi > 0) ops_.extreme_lists_u8(high, high + to_right, t, hi, true, trim_lists_.data() + 32 * lo);
  }

  // S of lane `lane` of fill_trim_lists: `total` less its lo smallest cells
  // (rows from 0) and its hi largest (rows from `high_row`), modulo 2^64.
  std::uint64_t less_trims(std::uint64_t total, std::size_t lane, std::uint32_t lo, std::uint32_t hi,
                           std::uint32_t high_row) const {
    const std::uint64_t* fixed = table_.fixed.data();
    for (std::uint32_t j = 0; j < lo; ++j) total -= fixed[trim_lists_[32 * j + lane]];
    for (std::uint32_t j = 0; j < hi; ++j) total -= fixed[trim_lists_[32 * (high_row + j) + lane]];
    return total;
  }

  // The screen's undecided TM cells (ascending, full windows): S from the
  // window's histogram, moved from the previous cell's a cell at a time
  // when that is closer than a side (undecided cells come in runs), built
  // afresh otherwise; the histogram is left empty. Totals from the row's
  // prefix sums (window_total).
  void trimmed_undecided_u8(const std::uint8_t* x, const std::uint32_t* cells, std::size_t n,
                            std::uint32_t lo, std::uint32_t hi, std::uint8_t* mask) {
    const std::size_t t = static_cast<std::size_t>(c_.train), g = static_cast<std::size_t>(c_.guard);
    const auto window = [&](std::size_t c, auto op) {
      for (std::size_t j = c - g - t; j < c - g; ++j) op(x[j]);
      for (std::size_t j = c + g + 1; j <= c + g + t; ++j) op(x[j]);
    };
    const auto insert = [this](std::uint8_t v) { trimmed_.insert(v); };
    const auto erase = [this](std::uint8_t v) { trimmed_.erase(v); };
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t c = cells[k];
      if (k > 0 && c - cells[k - 1] < t) {
        for (std::size_t j = cells[k - 1]; j < c; ++j) {  // both sides move one cell right
          trimmed_.erase(x[j - g - t]);
          trimmed_.insert(x[j - g]);
          trimmed_.erase(x[j + g + 1]);
          trimmed_.insert(x[j + g + t + 1]);
        }
      } else {
        if (k > 0) window(cells[k - 1], erase);
        window(c, insert);
      }
      const std::uint64_t total = window_total(c - g - t, c - g, c + g + 1, c + g + 1 + t);
      mask[c] = trimmed_.trimmed(total, lo, hi) < limit64_[x[c]];
    }
    if (n > 0) window(cells[n - 1], erase);
  }

  // TM: the exact total of fixed[] over the bins [lb, le) and [rb, re) of a
  // window (full or truncated), from the row's prefix sums: uint16 where
  // trimmed16_ (exact modulo 2^16: every window's total fits) or uint64.
  std::uint64_t window_total(std::size_t lb, std::size_t le, std::size_t rb, std::size_t re) const {
    if (trimmed16_) {
      const std::uint16_t* p = p16_.data();
      return static_cast<std::uint16_t>((p[le] - p[lb]) + (p[re] - p[rb]));
    }
    const std::uint64_t* p = p64_.data();
    return (p[le] - p[lb]) + (p[re] - p[rb]);
  }

  // TM cell by cell with the trims of each (truncated) window: S, the
  // reference's integer, without the sort; the threshold the reference's
  // expression. Where every window size's trims are at most kTrimLists a side
  // (edge_lists_), 32 cells at a time: the bins the windows reach are copied
  // with those beyond the row as padding (255 for the smallest cells, 0 for
  // the largest: a pad only ties with cells of its value, so each lane's lists
  // hold its own window's values) and S is the window's total less the lane's
  // trims. Otherwise the histogram.
  void trimmed_edge_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin,
                             std::size_t end, std::uint8_t* mask) {
    if (begin >= end) return;
    const int min_cells = c_.resolved_min_train_cells();
    const std::size_t reach = static_cast<std::size_t>(c_.train + c_.guard);
    if (edge_lists_) {  // buffer index k is the bin begin - reach + k
      const std::size_t span = (end - begin) + 2 * reach + 33;
      edge_low_.resize(span);
      edge_high_.resize(span);
      for (std::size_t k = 0; k < span; ++k) {
        const bool inside = k + begin >= reach && k + begin - reach < bins;
        const std::uint8_t v = inside ? x[k + begin - reach] : 0;
        edge_low_[k] = inside ? v : 255;
        edge_high_[k] = v;
      }
    }
    for (std::size_t c0 = begin; c0 < end; c0 += 32) {
      const std::size_t c1 = std::min(end, c0 + 32);
      std::array<WindowRanges, 32> windows;
      std::uint32_t lo_max = 0, hi_max = 0;
      for (std::size_t i = c0; i < c1; ++i) {
        const WindowRanges& w = windows[i - c0] = window_ranges(i, bins, c_.train, c_.guard);
        const int n = w.cells().total();
        if (n < min_cells) continue;
        const Estimator& est = estimators_[static_cast<std::size_t>(n)];
        lo_max = std::max(lo_max, static_cast<std::uint32_t>(est.trim_lo));
        hi_max = std::max(hi_max, static_cast<std::uint32_t>(est.trim_hi));
      }
      if (edge_lists_) fill_trim_lists(edge_low_.data() + (c0 - begin), edge_high_.data() + (c0 - begin), lo_max, hi_max);
      for (std::size_t i = c0; i < c1; ++i) {
        const WindowRanges& w = windows[i - c0];
        const int n = w.cells().total();
        mask[i] = 0;
        if (n < min_cells) continue;
        const Estimator& est = estimators_[static_cast<std::size_t>(n)];
        const auto lo = static_cast<std::uint32_t>(est.trim_lo), hi = static_cast<std::uint32_t>(est.trim_hi);
        const std::uint64_t sum =
            edge_lists_ ? less_trims(window_total(w.left_begin, w.left_end, w.right_begin, w.right_end), i - c0,
                                     lo, hi, lo_max)
                        : trimmed_({x + w.left_begin, w.left_end - w.left_begin},
                                   {x + w.right_begin, w.right_end - w.right_begin}, lo, hi);
        const double z = static_cast<double>(sum) * factors_[static_cast<std::size_t>(n) - lo - hi];
        mask[i] = table_.value[x[i]] > reference::threshold_of(c_, z);
      }
    }
  }

  // CA/GO/SO in any domain: exact 64-bit prefix sums and the limit table.
  std::size_t limit64_row(const std::uint8_t* x, std::size_t bins, std::size_t f0, std::size_t f1,
                          std::uint8_t* mask) {
    p64_.resize(bins + 1);
    ops_.prefix_u64(x, bins, table_.fixed.data(), p64_.data());
    const std::size_t done = ops_.limit_test_u64(x, p64_.data(), f0, f1, c_.train, c_.guard,
                                                 stat_, limit64_.data(), mask);
    if (done == f1) return f1;
    const std::size_t t = static_cast<std::size_t>(c_.train), g = static_cast<std::size_t>(c_.guard);
    const std::uint64_t* p = p64_.data();
    for (std::size_t i = f0; i < f1; ++i) {
      const std::uint64_t left = p[i - g] - p[i - g - t];
      const std::uint64_t right = p[i + g + t + 1] - p[i + g + 1];
      const std::uint64_t u = stat_ == WindowStat::sum        ? left + right
                              : stat_ == WindowStat::max_side ? std::max(left, right)
                                                              : std::min(left, right);
      mask[i] = u < limit64_[x[i]];
    }
    return f1;
  }

  // The reference arithmetic, cell by cell, for bins [begin, end).
  void reference_cells_u8(const std::uint8_t* x, std::size_t bins, std::size_t begin,
                          std::size_t end, std::uint8_t* mask) {
    const RowU8Direct row(table_, x);
    const int min_cells = c_.resolved_min_train_cells();
    for (std::size_t i = begin; i < end; ++i) {
      const WindowRanges w = window_ranges(i, bins, c_.train, c_.guard);
      mask[i] = 0;
      if (w.cells().total() < min_cells) continue;
      const double z = reference::estimate(row, w, estimators_[w.cells().total()], window_u8_);
      mask[i] = row.value(i) > reference::threshold_of(c_, z);
    }
  }

  // Maps requested: the whole row with the reference arithmetic.
  void reference_row_u8(const std::uint8_t* x, std::size_t bins, std::size_t g0, std::size_t g1,
                        std::size_t a, std::uint8_t* mask, Detections& out) {
    if (c_.detector == DetectorKind::kstrongest) {
      kstrongest_u8(x, g0, g1, mask);
      if (!out.threshold.empty())
        std::fill(out.threshold.begin() + static_cast<std::ptrdiff_t>(a * bins + g0),
                  out.threshold.begin() + static_cast<std::ptrdiff_t>(a * bins + g1),
                  static_cast<float>(c_.z_min));
      return;
    }
    RowU8 row(table_, p64_);
    row.load(x, bins);
    reference_maps(row, bins, g0, g1, a, mask, out, window_u8_);
  }

  template <class Row, class Window>
  void reference_maps(const Row& row, std::size_t bins, std::size_t g0, std::size_t g1,
                      std::size_t a, std::uint8_t* mask, Detections& out, Window& window) {
    const int min_cells = c_.resolved_min_train_cells();
    for (std::size_t i = g0; i < g1; ++i) {
      double threshold = c_.offset;
      mask[i] = 0;
      if (c_.uses_estimator()) {
        const WindowRanges w = window_ranges(i, bins, c_.train, c_.guard);
        if (w.cells().total() < min_cells) continue;
        const double z = reference::estimate(row, w, estimators_[w.cells().total()], window);
        threshold = reference::threshold_of(c_, z);
        if (!out.noise.empty()) out.noise[a * bins + i] = static_cast<float>(z);
      }
      if (!out.threshold.empty()) out.threshold[a * bins + i] = static_cast<float>(threshold);
      mask[i] = row.value(i) > threshold;
    }
  }

  // k-strongest by histogram: the k-th largest value tau, all cells above it,
  // and the farthest cells equal to it — the oracle's order (value, then the
  // farther bin), without sorting. Candidates (x >= lowest) are a few
  // percent of a Navtech row, so the ISA's histogram_at_least_u8 visits only
  // them, and its mark_strongest_u8 writes the mask with the ties from the
  // far end. tau is searched from the top 16 values at a time, then one at a
  // time in the group that holds it (a Navtech row's tau lies some 150 values
  // below 255). Only entries >= lowest are ever counted, so only those are
  // cleared.
  BFAR_VECTOR_LOOPS void kstrongest_u8(const std::uint8_t* x, std::size_t g0, std::size_t g1,
                                       std::uint8_t* mask) {
    const int lowest = kstrongest_lowest_;  // smallest x with v(x) >= z_min
    if (lowest > 255) {  // no candidate
      std::fill(mask + g0, mask + g1, std::uint8_t{0});
      return;
    }
    std::uint32_t* const histogram = histogram_.data();
    std::fill(histogram + lowest, histogram + 256, 0u);
    ops_.histogram_at_least_u8(x + g0, g1 - g0, static_cast<std::uint8_t>(lowest), histogram);
    const std::uint32_t k = static_cast<std::uint32_t>(c_.k);
    std::uint32_t above = 0;  // candidates greater than v
    int v = 255;
    for (; v - 15 >= lowest; v -= 16) {
      std::uint32_t group = 0;
      for (int j = v - 15; j <= v; ++j) group += histogram[j];
      if (above + group >= k) break;
      above += group;
    }
    for (; v >= lowest; --v) {
      if (above + histogram[v] >= k) {
        ops_.mark_strongest_u8(x + g0, g1 - g0, static_cast<std::uint8_t>(v), k - above, mask + g0);
        return;
      }
      above += histogram[v];
    }
    // Fewer than k candidates: all of them, x > lowest - 1 (every cell where lowest is 0).
    if (lowest == 0) std::fill(mask + g0, mask + g1, std::uint8_t{1});
    else ops_.mark_strongest_u8(x + g0, g1 - g0, static_cast<std::uint8_t>(lowest - 1), 0, mask + g0);
  }

  // ---- float rows --------------------------------------------------------------

  void row_f32(const RowF32& row, std::size_t bins, std::size_t g0, std::size_t g1, bool maps,
               std::size_t a, std::uint8_t* mask, Detections& out) {
    if (c_.detector == DetectorKind::kstrongest) {
      kstrongest_f32(row, g0, g1, mask);
      if (!out.threshold.empty())
        std::fill(out.threshold.begin() + static_cast<std::ptrdiff_t>(a * bins + g0),
                  out.threshold.begin() + static_cast<std::ptrdiff_t>(a * bins + g1),
                  static_cast<float>(c_.z_min));
      return;
    }
    const bool vectorized = !maps && c_.uses_estimator() && c_.estimator != EstimatorKind::os &&
                            c_.estimator != EstimatorKind::tm;
    const std::size_t reach = static_cast<std::size_t>(c_.train + c_.guard);
    const std::size_t f0 = std::max(g0, reach);
    const std::size_t f1 = bins > reach ? std::min(g1, bins - reach) : 0;
    if (!vectorized || f0 >= f1) {
      reference_maps(row, bins, g0, g1, a, mask, out, window_f64_);
      return;
    }
    reference_maps(row, bins, g0, f0, a, mask, out, window_f64_);
    const double b = c_.detector == DetectorKind::cfar ? 0.0 : c_.offset;
    const double inv = 1.0 / static_cast<double>(cells_in_mean_);
    const double* v = mapped_.data();
    std::size_t done;
    if (prefix_sums_f64(v, bins)) {
      // Window sums from prefix sums, with the cells near their threshold
      // (beyond the sums' error bound from it: none, mostly) left to the
      // reference's sums in order, so the mask is still the oracle's.
      undecided_.resize(bins + kListSlack);
      std::size_t open = 0;
      // Every prefix sum is within (n + 16) u of itself of the exact sum: no
      // entry has more than n + 16 roundings, and the values are nonnegative.
      const double prefix_error = 1.1 * static_cast<double>(bins + 16) * 0x1p-53;
      done = ops_.prefix_test_f64(v, p_f64_.data(), f0, f1, c_.train, c_.guard, stat_, inv, c_.scale, b,
                                  prefix_error, mask, undecided_.data(), &open);
      for (std::size_t k = 0; k < open; ++k)
        reference_maps(row, bins, undecided_[k], undecided_[k] + 1, a, mask, out, window_f64_);
    } else {
      done = ops_.direct_test_f64(v, f0, f1, c_.train, c_.guard, stat_, inv, c_.scale, b, mask);
    }
    reference_maps(row, bins, done, g1, a, mask, out, window_f64_);
  }

  // The prefix sums of a row of mapped values into p_f64_; false where a
  // value has its sign bit set or the total is not finite (then the window
  // sums are taken in order).
  bool prefix_sums_f64(const double* v, std::size_t bins) {
    std::uint64_t sign_bits = 0;  // a loop the compiler vectorizes
    for (std::size_t i = 0; i < bins; ++i) sign_bits |= std::bit_cast<std::uint64_t>(v[i]);
    if (sign_bits >> 63) return false;
    p_f64_.resize(bins + 1);
    ops_.prefix_f64(v, bins, p_f64_.data());
    return std::isfinite(p_f64_[bins]);
  }

  void kstrongest_f32(const RowF32& row, std::size_t g0, std::size_t g1, std::uint8_t* mask) {
    std::fill(mask + g0, mask + g1, std::uint8_t{0});
    candidates_.clear();
    for (std::size_t i = g0; i < g1; ++i)
      if (row.value(i) >= c_.z_min) candidates_.push_back(i);
    const std::size_t keep = std::min(candidates_.size(), static_cast<std::size_t>(c_.k));
    std::nth_element(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep),
                     candidates_.end(), [&](std::size_t p, std::size_t q) {
                       const float xp = row.stored(p), xq = row.stored(q);
                       return xp != xq ? xp > xq : p > q;
                     });
    for (std::size_t j = 0; j < keep; ++j) mask[candidates_[j]] = 1;
  }

  // ---- output --------------------------------------------------------------------

  // Points from the 0/1 mask bytes of bins [g0, g1), in bin order: the bits
  // of 32 mask bytes at a time, a loop over the set ones, each point written
  // through a pointer into a row-sized scratch that is appended to the
  // points at once (not a capacity check and a store of the vector's end per
  // point, nor a branch per 8 bytes).
  static std::uint32_t bits32(const std::uint8_t* p) noexcept {
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    const auto low = static_cast<std::uint32_t>(_mm_movemask_epi8(
        _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)), zero)));
    const auto high = static_cast<std::uint32_t>(_mm_movemask_epi8(
        _mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)), zero)));
    return ~(low | high << 16);
#else
    return bits_of(p, 32);
#endif
  }
  // The same for the first n <= 32 bytes, one at a time.
  static std::uint32_t bits_of(const std::uint8_t* p, std::size_t n) noexcept {
    std::uint32_t bits = 0;
    for (std::size_t k = 0; k < n; ++k) bits |= std::uint32_t{p[k] != 0} << k;
    return bits;
  }

  // The points of the mask's set cells in [begin, end), written from w on;
  // returns the end of what was written.
  template <class T>
  static Detection* put_marked(std::uint32_t azimuth, const T* x, const std::uint8_t* mask,
                               std::size_t begin, std::size_t end, Detection* w) {
    const auto put = [&](std::size_t base, std::uint32_t bits) {
      for (; bits != 0; bits &= bits - 1) {
        const std::size_t bin = base + static_cast<std::size_t>(__builtin_ctz(bits));
        *w++ = {azimuth, static_cast<std::uint32_t>(bin), static_cast<float>(x[bin])};
      }
    };
    std::size_t i = begin;
    for (; i + 32 <= end; i += 32) put(i, bits32(mask + i));
    put(i, bits_of(mask + i, end - i));  // the last bins, fewer than 32
    return w;
  }

  template <class T>
  void emit(std::size_t a, const T* x, std::size_t g0, std::size_t g1, const std::uint8_t* mask,
            Detections& out) {
    if (row_points_.size() < g1 - g0) row_points_.resize(g1 - g0);
    Detection* const first = row_points_.data();
    const auto azimuth = static_cast<std::uint32_t>(a);
    Detection* w;
    if (listed_.end > listed_.begin) {
      // The span's detections are the listed cells the exact test marked:
      // each is written, and kept where its mask is 1 (no branch to mispredict).
      w = put_marked(azimuth, x, mask, g0, listed_.begin, first);
      for (std::size_t k = 0; k < listed_.count; ++k) {
        const std::uint32_t bin = undecided_[k];
        *w = {azimuth, bin, static_cast<float>(x[bin])};
        w += mask[bin];
      }
      w = put_marked(azimuth, x, mask, listed_.end, g1, w);
    } else {
      w = put_marked(azimuth, x, mask, g0, g1, first);
    }
    out.points.insert(out.points.end(), first, w);
  }

  DetectorConfig c_;
  const RowOps& ops_;
  const DomainTable& table_;
  std::vector<Estimator> estimators_;  ///< by number of training cells
  std::vector<double> factors_;        ///< mean_factor by number of cells
  U8Path u8_path_ = U8Path::reference;
  WindowStat stat_ = WindowStat::sum;
  int cells_in_mean_ = 1;
  std::array<std::uint16_t, 256> limit16_{};
  std::array<std::uint64_t, 256> limit64_{};
  LimitTest limit_test_;
  std::optional<LineScreen> screen_;
  std::array<std::uint8_t, 256> q_{};
  std::vector<std::uint8_t> edge_rank_;  ///< edge_ranks(), for rows of edge_rank_bins_
  std::size_t edge_rank_bins_ = 0;
  int rank_ = 1, never_max_ = -1, level_min_ = 256, kstrongest_lowest_ = 256;
  // Scratch, sized on first use.
  std::vector<std::uint16_t> p16_;
  std::array<std::uint32_t, 256> histogram_{};  ///< kstrongest_u8's, entries >= lowest in use
  std::array<std::uint64_t, 256> dropped_fixed_{};  ///< TM: (trim_lo + trim_hi) * fixed[v], full windows
  std::array<std::uint32_t, 256> limit32_{};        ///< TM: limit64_ where trimmed16_
  std::array<std::uint8_t, 2 * kTrimLists * 32> trim_lists_{};  ///< what fill_trim_lists finds
  bool trimmed16_ = false;  ///< TM takes the uint16 screen (raw domain, windows <= 254 cells)
  bool full_lists_ = false;  ///< TM's full windows take the trims' lists (trims <= kTrimLists a side)
  bool edge_lists_ = false;  ///< TM's range ends take them (every size's trims <= kTrimLists)
  std::vector<std::uint8_t> edge_low_, edge_high_;  ///< trimmed_edge_cells_u8's padded bins
  std::vector<std::uint32_t> undecided_;
  std::vector<std::uint64_t> p64_;
  std::vector<std::uint8_t> row_mask_, window_u8_;
  TrimmedSums trimmed_{table_.fixed.data()};  // TM's undecided windows (no allocation)
  std::vector<std::uint8_t> side_max_, side_min_;  ///< trimmed_cells_u8's window extremes
  std::vector<double> mapped_, window_f64_;
  std::vector<std::size_t> candidates_;
  std::vector<Detection> row_points_;  ///< emit()'s scratch, a row of points
  std::vector<double> p_f64_;          ///< a float row's prefix sums
  /// Where a row's line screen has no sure-detection side (amplitude and power
  /// domains), its detections in [begin, end) are exactly the `count` cells
  /// of undecided_ that the exact test marked, so emit() reads them from the
  /// list rather than scanning that span of the mask. Empty: scan it all.
  struct ListedSpan {
    std::size_t begin = 0, end = 0, count = 0;
  } listed_;
};

class SimdBackend final : public Backend {
 public:
  using Supported = bool (*)() noexcept;
  using Ops = const RowOps& (*)();
  using Describe = std::string (*)();
  SimdBackend(const char* name, Describe describe_fn, Supported is_supported, Ops ops)
      : name_(name), describe_(describe_fn), supported_(is_supported), ops_(ops) {}

  std::string_view name() const noexcept override { return name_; }
  std::string describe() const override { return describe_(); }
  bool supported() const noexcept override { return supported_(); }
  std::unique_ptr<Kernel> make_kernel(const DetectorConfig& config) const override {
    return std::make_unique<SimdKernel>(config, ops_());
  }

 private:
  const char* name_;
  Describe describe_;
  Supported supported_;
  Ops ops_;
};

const RowOps& avx512_ops_here() { return avx512_row_ops(avx512_screen_for_this_cpu()); }

std::string describe_avx512() {
  return std::string("AVX-512 F+BW: uint16 prefix sums, 32-lane tables (raw), ") +
         (avx512_screen_for_this_cpu() == Avx512Screen::wide
              ? "512-bit line screen (int16 lines, float beyond 64-cell means)"
              : "AVX2's line screen and prefix sums (amplitude, power)") +
         ", exact fix-up";
}

std::string describe_avx2() {
  return "AVX2: uint16 prefix sums, line screen (int16 lines, float beyond 64-cell means or a "
         "fractional raw a), exact fix-up";
}

}  // namespace

const Backend& avx512_backend() {
  static const SimdBackend backend("avx512", describe_avx512, cpu_supports_avx512, avx512_ops_here);
  return backend;
}

const Backend& avx2_backend() {
  static const SimdBackend backend("avx2", describe_avx2, cpu_supports_avx2, avx2_row_ops);
  return backend;
}

}  // namespace bfar::cpu
