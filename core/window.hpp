// The training window of one cell under test, shared by every backend and by
// the threshold math so that truncation rules cannot drift apart.
#pragma once

#include <algorithm>
#include <cstddef>

namespace bfar {

/// Training cells that exist on each side of a CUT.
struct WindowCells {
  int left = 0;
  int right = 0;
  int total() const noexcept { return left + right; }
  bool operator==(const WindowCells&) const = default;
};

/// Half-open bin ranges of the training cells of the CUT at `bin`:
/// left = [bin-guard-train, bin-guard), right = (bin+guard, bin+guard+train],
/// both clipped to [0, bins). Windows never wrap.
struct WindowRanges {
  std::size_t left_begin = 0, left_end = 0;
  std::size_t right_begin = 0, right_end = 0;
  WindowCells cells() const noexcept {
    return {static_cast<int>(left_end - left_begin), static_cast<int>(right_end - right_begin)};
  }
};

inline WindowRanges window_ranges(std::size_t bin, std::size_t bins, int train,
                                  int guard) noexcept {
  const auto t = static_cast<std::size_t>(train);
  const auto g = static_cast<std::size_t>(guard);
  WindowRanges w;
  w.left_end = bin >= g ? bin - g : 0;
  w.left_begin = w.left_end >= t ? w.left_end - t : 0;
  w.right_begin = std::min(bins, bin + g + 1);
  w.right_end = std::min(bins, bin + g + 1 + t);
  return w;
}

/// OS rank in a window of n_eff cells that keeps the quantile of `rank` in
/// the full window of n_full cells: max(1, round(rank * n_eff / n_full)),
/// rounding halves up, in integers. Equals `rank` when n_eff == n_full.
inline int effective_rank(int rank, int n_full, int n_eff) noexcept {
  const long long r = (static_cast<long long>(rank) * n_eff + n_full / 2) / n_full;
  return static_cast<int>(std::clamp<long long>(r, 1, n_eff));
}

/// TM trim count rescaled to a truncated window: floor(trim * n_eff / n_full).
/// Keeps trim_lo + trim_hi < n_eff whenever it holds for the full window.
inline int effective_trim(int trim, int n_full, int n_eff) noexcept {
  return static_cast<int>(static_cast<long long>(trim) * n_eff / n_full);
}

}  // namespace bfar
