// TrimmedSums: a uint8 window as a histogram, for the exact sums of TM (the
// trimmed mean) without sorting the window (simd_kernel.cpp; the window minima
// and maxima that let the kernel skip most windows are the ISAs'
// window_extremes_u8, row_ops.hpp).
//
// The reference sorts every window and adds the fixed-point values of the
// sorted cells [lo, n - hi) (reference_rows.hpp, RowU8Cells::sorted_mean).
// That sum is the window's total less its lo smallest and hi largest cells,
// whichever order the equal values come in. Here the ends are read off the
// histogram from its occupied values (a 256-bit set, scanned with bit
// counts), at most lo + hi steps. All sums are uint64 modulo 2^64, like the
// reference's, so the result is the same integer (domain.hpp: the window
// sums of every domain fit).
//
// Contract: lo + hi <= the window's cells. No allocation, no errors. Not
// thread-safe (one per kernel).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace bfar::cpu {

class TrimmedSums {
 public:
  /// An empty histogram over the fixed-point values `fixed[0..255]`.
  explicit TrimmedSums(const std::uint64_t* fixed) noexcept : fixed_(fixed) {}

  /// The histogram as a running window, for windows that move a cell at a
  /// time (undecided cells come in runs): insert() and erase() one cell,
  /// trimmed() the sum without the lo smallest and hi largest, given the
  /// window's total. Erase every cell inserted before operator() is used.
  void insert(std::uint8_t v) noexcept { add(v); }
  void erase(std::uint8_t v) noexcept {
    if (--counts_[v] == 0) occupied_[v >> 6] &= ~(std::uint64_t{1} << (v & 63u));
  }
  std::uint64_t trimmed(std::uint64_t total, std::uint32_t lo, std::uint32_t hi) const noexcept {
    return total - lowest(lo) - highest(hi);
  }

  /// Sum of fixed[] over the window made of the cells `left` and `right`,
  /// without its `lo` smallest and `hi` largest cells. The histogram is
  /// empty again afterwards (only the counts these cells touched are reset).
  std::uint64_t operator()(std::span<const std::uint8_t> left, std::span<const std::uint8_t> right,
                           std::uint32_t lo, std::uint32_t hi) noexcept {
    std::uint64_t total = 0;
    for (const std::uint8_t v : left) total += add(v);
    for (const std::uint8_t v : right) total += add(v);
    const std::uint64_t kept = total - lowest(lo) - highest(hi);
    for (const std::uint8_t v : left) counts_[v] = 0;
    for (const std::uint8_t v : right) counts_[v] = 0;
    occupied_.fill(0);
    return kept;
  }

 private:
  std::uint64_t add(std::uint8_t v) noexcept {
    ++counts_[v];
    occupied_[v >> 6] |= std::uint64_t{1} << (v & 63u);
    return fixed_[v];
  }

  // Sum of the `need` smallest cells: occupied values upwards.
  std::uint64_t lowest(std::uint32_t need) const noexcept {
    std::uint64_t sum = 0;
    for (unsigned word = 0; word < 4 && need > 0; ++word) {
      for (std::uint64_t bits = occupied_[word]; bits != 0 && need > 0; bits &= bits - 1) {
        const unsigned v = word * 64 + static_cast<unsigned>(std::countr_zero(bits));
        const std::uint32_t take = std::min(counts_[v], need);
        sum += std::uint64_t{take} * fixed_[v];
        need -= take;
      }
    }
    return sum;
  }

  // Sum of the `need` largest cells: occupied values downwards.
  std::uint64_t highest(std::uint32_t need) const noexcept {
    std::uint64_t sum = 0;
    for (unsigned word = 4; word-- > 0 && need > 0;) {
      for (std::uint64_t bits = occupied_[word]; bits != 0 && need > 0;) {
        const unsigned top = 63u - static_cast<unsigned>(std::countl_zero(bits));
        bits &= ~(std::uint64_t{1} << top);
        const unsigned v = word * 64 + top;
        const std::uint32_t take = std::min(counts_[v], need);
        sum += std::uint64_t{take} * fixed_[v];
        need -= take;
      }
    }
    return sum;
  }

  const std::uint64_t* fixed_;
  std::array<std::uint32_t, 256> counts_{};
  std::array<std::uint64_t, 4> occupied_{};
};

}  // namespace bfar::cpu
