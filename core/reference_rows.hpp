// The reference rows: the exact per-cell arithmetic of the detectors.
//
// The scalar backend is built from these; the vectorized backends use them
// for the cells they do not vectorize (truncated windows at the range ends,
// the threshold and noise maps; TM on float32) and build their lookup tables
// from the same expressions, so that every backend gives bit-identical uint8
// masks.
//
// The fixed expressions (docs/architecture.md, *The exactness contract*), with contraction
// forbidden:
//   uint8   Z = double(S) * c_m,  c_m = 2^-frac_bits / m   (S: exact integer sum of m cells)
//   float   Z = (sum of the mapped cells in double, left to right) * (1 / m)
//   bfar    T = a * Z + b;   cfar  T = a * Z;   fixed  T = b;   detection: v > T
// T is nondecreasing in S (IEEE rounding is monotone and a >= 0), which the
// table-driven kernels rely on.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "bfar/core/detector_config.hpp"
#include "bfar/core/domain.hpp"
#include "bfar/core/scan.hpp"
#include "bfar/core/threshold_math.hpp"
#include "bfar/core/window.hpp"

namespace bfar::reference {

/// c_m of the uint8 mean: 2^-frac_bits / m.
inline double mean_factor(const DomainTable& t, std::size_t m) {
  return t.unit / static_cast<double>(m);
}

/// Tested bins [begin, end): the range gate with the reference comparison
/// (range grows with the bin, so the gate is one interval).
template <class T>
std::pair<std::size_t, std::size_t> gate_bins(const ScanView<T>& scan, const DetectorConfig& c) {
  std::size_t begin = 0, end = scan.bins;
  const auto inside = [&](std::size_t i) {
    const double r = scan.range_of_bin(i);
    return r >= c.min_range_m && r <= c.max_range_m;
  };
  while (begin < end && !inside(begin)) ++begin;
  while (end > begin && !inside(end - 1)) --end;
  return {begin, end};
}

/// Number of U in [0, u_max] with threshold(U) < v, for a nondecreasing
/// threshold: then threshold(U) < v exactly when U < the result. The vector
/// and device backends build their exact lookup tables with it.
template <class U, class Threshold>
U count_below_between(U lo, U hi, double v, const Threshold& threshold) {  // answer in [lo, hi]
  while (lo < hi) {
    const U mid = lo + (hi - lo) / 2;
    if (threshold(mid) < v) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}
template <class U, class Threshold>
U count_below(U u_max, double v, const Threshold& threshold) {
  return count_below_between(U{0}, u_max + 1, v, threshold);
}

/// count_below, searched outward from a guess in steps that double, then
/// bisected: the same result whatever the guess, in a few evaluations of the
/// threshold when the guess is close (log2 of its error, twice).
template <class U, class Threshold>
U count_below_near(U u_max, double v, const Threshold& threshold, U guess) {
  guess = std::min(guess, u_max);
  U lo = 0, hi = u_max + 1;  // answer in [lo, hi]
  if (threshold(guess) < v) {
    lo = guess + 1;
    for (U step = 1; step <= hi - lo; step = step <= (hi - lo) / 2 ? 2 * step : hi - lo + 1) {
      const U probe = lo + step - 1;
      if (!(threshold(probe) < v)) {
        hi = probe;
        break;
      }
      lo = probe + 1;
    }
  } else {
    hi = guess;
    for (U step = 1; step <= hi - lo; step = step <= (hi - lo) / 2 ? 2 * step : hi - lo + 1) {
      const U probe = hi - step;
      if (threshold(probe) < v) {
        lo = probe + 1;
        break;
      }
      hi = probe;
    }
  }
  return count_below_between(lo, hi, v, threshold);
}

/// T from Z for the threshold detectors.
inline double threshold_of(const DetectorConfig& c, double z) {
  switch (c.detector) {
    case DetectorKind::cfar: return c.scale * z;
    case DetectorKind::bfar: return c.scale * z + c.offset;
    default: return c.offset;
  }
}

// The cells of one uint8 row in a fixed-point domain: what RowU8 and
// RowU8Direct share (everything but the window sums).
class RowU8Cells {
 public:
  double value(std::size_t i) const { return t_.value[row_[i]]; }
  // Mean of the sorted window cells [lo, hi) (TM): exact fixed-point sum.
  double sorted_mean(const std::vector<std::uint8_t>& sorted, std::size_t lo, std::size_t hi) const {
    std::uint64_t sum = 0;
    for (std::size_t j = lo; j < hi; ++j) sum += t_.fixed[sorted[j]];
    return static_cast<double>(sum) * mean_factor(t_, hi - lo);
  }
  double sorted_value(const std::vector<std::uint8_t>& sorted, std::size_t j) const {
    return t_.value[sorted[j]];
  }
  void gather(const WindowRanges& w, std::vector<std::uint8_t>& out) const {
    out.clear();
    out.insert(out.end(), row_ + w.left_begin, row_ + w.left_end);
    out.insert(out.end(), row_ + w.right_begin, row_ + w.right_end);
  }

 protected:
  RowU8Cells(const DomainTable& table, const std::uint8_t* row) : t_(table), row_(row) {}

  const DomainTable& t_;
  const std::uint8_t* row_;
};

// One row of a uint8 scan in a fixed-point domain. Window sums come from
// modular 64-bit prefix sums, which are exact (domain.hpp).
class RowU8 : public RowU8Cells {
 public:
  RowU8(const DomainTable& table, std::vector<std::uint64_t>& prefix)
      : RowU8Cells(table, nullptr), prefix_(prefix) {}

  void load(const std::uint8_t* row, std::size_t bins) {
    row_ = row;
    prefix_.resize(bins + 1);
    prefix_[0] = 0;
    for (std::size_t i = 0; i < bins; ++i) prefix_[i + 1] = prefix_[i] + t_.fixed[row[i]];
  }
  float stored(std::size_t i) const { return static_cast<float>(row_[i]); }
  int rank_key(std::size_t i) const { return row_[i]; }
  // Mean of the cells [b1, e1) and [b2, e2): the exact sum times c_m.
  double mean(std::size_t b1, std::size_t e1, std::size_t b2, std::size_t e2) const {
    const std::uint64_t sum = (prefix_[e1] - prefix_[b1]) + (prefix_[e2] - prefix_[b2]);
    return static_cast<double>(sum) * mean_factor(t_, (e1 - b1) + (e2 - b2));
  }

 private:
  std::vector<std::uint64_t>& prefix_;
};

// A uint8 row without prefix sums: window sums are summed directly, giving
// the same exact integers as RowU8. For backends that evaluate only a few
// cells of a row with the reference arithmetic (the range ends).
class RowU8Direct : public RowU8Cells {
 public:
  RowU8Direct(const DomainTable& table, const std::uint8_t* row) : RowU8Cells(table, row) {}
  double mean(std::size_t b1, std::size_t e1, std::size_t b2, std::size_t e2) const {
    std::uint64_t sum = 0;
    for (std::size_t i = b1; i < e1; ++i) sum += t_.fixed[row_[i]];
    for (std::size_t i = b2; i < e2; ++i) sum += t_.fixed[row_[i]];
    return static_cast<double>(sum) * mean_factor(t_, (e1 - b1) + (e2 - b2));
  }
};

// One row of a float scan, mapped to the domain in double. Window sums are
// direct double sums (left to right): float prefix sums lose digits over
// 3768 bins, and the power domain spans 10^12, too much even for double
// prefix differences (docs/architecture.md, *The exactness contract*).
class RowF32 {
 public:
  RowF32(Domain domain, std::vector<double>& mapped) : domain_(domain), mapped_(mapped) {}

  void load(const float* row, std::size_t bins) {
    row_ = row;
    mapped_.resize(bins);
    // The domain chosen once per row, so the raw domain's loop is a plain
    // conversion the compiler vectorizes.
    if (domain_ == Domain::raw)
      for (std::size_t i = 0; i < bins; ++i) mapped_[i] = row[i];
    else
      for (std::size_t i = 0; i < bins; ++i) mapped_[i] = to_domain(row[i], domain_);
  }
  double value(std::size_t i) const { return mapped_[i]; }
  float stored(std::size_t i) const { return row_[i]; }
  float rank_key(std::size_t i) const { return row_[i]; }
  double mean(std::size_t b1, std::size_t e1, std::size_t b2, std::size_t e2) const {
    double sum = 0.0;
    for (std::size_t i = b1; i < e1; ++i) sum += mapped_[i];
    for (std::size_t i = b2; i < e2; ++i) sum += mapped_[i];
    return sum * (1.0 / static_cast<double>((e1 - b1) + (e2 - b2)));
  }
  double sorted_mean(const std::vector<double>& sorted, std::size_t lo, std::size_t hi) const {
    double sum = 0.0;
    for (std::size_t j = lo; j < hi; ++j) sum += sorted[j];
    return sum * (1.0 / static_cast<double>(hi - lo));
  }
  double sorted_value(const std::vector<double>& sorted, std::size_t j) const { return sorted[j]; }
  void gather(const WindowRanges& w, std::vector<double>& out) const {
    out.clear();
    out.insert(out.end(), mapped_.begin() + static_cast<std::ptrdiff_t>(w.left_begin),
               mapped_.begin() + static_cast<std::ptrdiff_t>(w.left_end));
    out.insert(out.end(), mapped_.begin() + static_cast<std::ptrdiff_t>(w.right_begin),
               mapped_.begin() + static_cast<std::ptrdiff_t>(w.right_end));
  }

 private:
  Domain domain_;
  std::vector<double>& mapped_;
  const float* row_ = nullptr;
};

// Noise estimate Z of one CUT (docs/architecture.md, *Conventions*), in the mean convention.
template <class Row, class Window>
inline double estimate(const Row& row, const WindowRanges& w, const Estimator& est, Window& window) {
  const WindowCells cells = w.cells();
  switch (est.kind) {
    case EstimatorKind::ca:
      return row.mean(w.left_begin, w.left_end, w.right_begin, w.right_end);
    case EstimatorKind::go:
    case EstimatorKind::so: {
      // A truncated window with one side empty falls back to the other side.
      if (cells.left == 0 || cells.right == 0)
        return row.mean(w.left_begin, w.left_end, w.right_begin, w.right_end);
      const double left = row.mean(w.left_begin, w.left_end, w.left_end, w.left_end);
      const double right = row.mean(w.right_begin, w.right_end, w.right_end, w.right_end);
      return est.kind == EstimatorKind::go ? std::max(left, right) : std::min(left, right);
    }
    case EstimatorKind::os: {
      row.gather(w, window);
      const auto kth = window.begin() + (est.rank - 1);
      std::nth_element(window.begin(), kth, window.end());
      return row.sorted_value(window, static_cast<std::size_t>(est.rank - 1));
    }
    case EstimatorKind::tm: {
      row.gather(w, window);
      std::sort(window.begin(), window.end());
      return row.sorted_mean(window, static_cast<std::size_t>(est.trim_lo),
                             window.size() - static_cast<std::size_t>(est.trim_hi));
    }
  }
  return 0.0;
}

}  // namespace bfar::reference
