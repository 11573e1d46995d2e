// The scalar reference backend: plain, obviously right code, the oracle that
// every faster backend is tested against. Speed is not its point; it uses
// prefix sums where they are natural (exact fixed-point sums for uint8).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bfar/kernels/backend.hpp"
#include "bfar/kernels/domain.hpp"
#include "bfar/kernels/registry.hpp"
#include "bfar/kernels/threshold_math.hpp"
#include "bfar/kernels/window.hpp"

namespace bfar {
namespace {

// One row of a uint8 scan in a fixed-point domain. Window sums come from
// modular 64-bit prefix sums, which are exact (domain.hpp).
class RowU8 {
 public:
  RowU8(const DomainTable& table, std::vector<std::uint64_t>& prefix) : t_(table), prefix_(prefix) {}

  void load(const std::uint8_t* row, std::size_t bins) {
    row_ = row;
    prefix_.resize(bins + 1);
    prefix_[0] = 0;
    for (std::size_t i = 0; i < bins; ++i) prefix_[i + 1] = prefix_[i] + t_.fixed[row[i]];
  }
  double value(std::size_t i) const { return t_.value[row_[i]]; }
  float stored(std::size_t i) const { return static_cast<float>(row_[i]); }
  int rank_key(std::size_t i) const { return row_[i]; }
  // Mean of the cells [b1, e1) and [b2, e2): the exact sum, then one
  // conversion, one scaling by 2^-frac_bits and one division — the
  // expression every backend uses.
  double mean(std::size_t b1, std::size_t e1, std::size_t b2, std::size_t e2) const {
    const std::uint64_t sum = (prefix_[e1] - prefix_[b1]) + (prefix_[e2] - prefix_[b2]);
    return static_cast<double>(sum) * t_.unit / static_cast<double>((e1 - b1) + (e2 - b2));
  }
  // Mean of the sorted window cells [lo, hi) (TM): exact fixed-point sum.
  double sorted_mean(const std::vector<std::uint8_t>& sorted, std::size_t lo, std::size_t hi) const {
    std::uint64_t sum = 0;
    for (std::size_t j = lo; j < hi; ++j) sum += t_.fixed[sorted[j]];
    return static_cast<double>(sum) * t_.unit / static_cast<double>(hi - lo);
  }
  double sorted_value(const std::vector<std::uint8_t>& sorted, std::size_t j) const {
    return t_.value[sorted[j]];
  }
  void gather(const WindowRanges& w, std::vector<std::uint8_t>& out) const {
    out.clear();
    out.insert(out.end(), row_ + w.left_begin, row_ + w.left_end);
    out.insert(out.end(), row_ + w.right_begin, row_ + w.right_end);
  }

 private:
  const DomainTable& t_;
  std::vector<std::uint64_t>& prefix_;
  const std::uint8_t* row_ = nullptr;
};

// One row of a float scan, mapped to the domain in double. Window sums are
// direct double sums (left to right): float prefix sums lose digits over
// 3768 bins, and the power domain spans 10^12, too much even for double
// prefix differences (DESIGN.md §3).
class RowF32 {
 public:
  RowF32(Domain domain, std::vector<double>& mapped) : domain_(domain), mapped_(mapped) {}

  void load(const float* row, std::size_t bins) {
    row_ = row;
    mapped_.resize(bins);
    for (std::size_t i = 0; i < bins; ++i) mapped_[i] = to_domain(row[i], domain_);
  }
  double value(std::size_t i) const { return mapped_[i]; }
  float stored(std::size_t i) const { return row_[i]; }
  float rank_key(std::size_t i) const { return row_[i]; }
  double mean(std::size_t b1, std::size_t e1, std::size_t b2, std::size_t e2) const {
    double sum = 0.0;
    for (std::size_t i = b1; i < e1; ++i) sum += mapped_[i];
    for (std::size_t i = b2; i < e2; ++i) sum += mapped_[i];
    return sum / static_cast<double>((e1 - b1) + (e2 - b2));
  }
  double sorted_mean(const std::vector<double>& sorted, std::size_t lo, std::size_t hi) const {
    double sum = 0.0;
    for (std::size_t j = lo; j < hi; ++j) sum += sorted[j];
    return sum / static_cast<double>(hi - lo);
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

// Noise estimate Z of one CUT (DESIGN.md §2), in the mean convention.
template <class Row, class Window>
double estimate(const Row& row, const WindowRanges& w, const Estimator& est, Window& window) {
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

class ScalarKernel final : public Kernel {
 public:
  explicit ScalarKernel(const DetectorConfig& config) : c_(config) {
    // OS ranks and TM trims depend only on how many training cells exist.
    if (c_.uses_estimator())
      for (int n = 0; n <= c_.full_window_cells(); ++n) {
        const int left = std::min(n, c_.train);
        estimators_.push_back(n == 0 ? Estimator{c_.estimator}
                                     : estimator_at(c_, WindowCells{left, n - left}));
      }
  }

  void run(const ScanViewU8& scan, const OutputRequest& request, Detections& out) override {
    RowU8 row(domain_table(c_.domain), prefix_);
    run_scan(scan, row, window_u8_, request, out);
  }
  void run(const ScanViewF32& scan, const OutputRequest& request, Detections& out) override {
    RowF32 row(c_.domain, mapped_);
    run_scan(scan, row, window_f64_, request, out);
  }

 private:
  template <class T, class Row, class Window>
  void run_scan(const ScanView<T>& scan, Row& row, Window& window, const OutputRequest& request,
                Detections& out) {
    out.reset(scan.azimuths, scan.bins, request);
    for (std::size_t a = 0; a < scan.azimuths; ++a) {
      if (!scan.is_valid(a)) continue;
      row.load(scan.row(a), scan.bins);
      if (c_.detector == DetectorKind::kstrongest)
        kstrongest_row(scan, a, row, out);
      else
        threshold_row(scan, a, row, window, out);
    }
  }

  template <class T>
  bool in_range_gate(const ScanView<T>& scan, std::size_t bin) const {
    const double r = scan.range_of_bin(bin);
    return r >= c_.min_range_m && r <= c_.max_range_m;
  }

  template <class Row>
  void emit(Detections& out, std::size_t a, std::size_t i, const Row& row) const {
    out.points.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(i), row.stored(i)});
    if (!out.mask.empty()) out.mask[a * out.bins + i] = 1;
  }

  // bfar / cfar / fixed: T = a*Z + b (or a*Z, or b); detection when x > T.
  template <class T, class Row, class Window>
  void threshold_row(const ScanView<T>& scan, std::size_t a, const Row& row, Window& window,
                     Detections& out) const {
    const int min_cells = c_.resolved_min_train_cells();
    for (std::size_t i = 0; i < scan.bins; ++i) {
      if (!in_range_gate(scan, i)) continue;
      double threshold = c_.offset;
      if (c_.uses_estimator()) {
        const WindowRanges w = window_ranges(i, scan.bins, c_.train, c_.guard);
        if (w.cells().total() < min_cells) continue;
        const double z = estimate(row, w, estimators_[w.cells().total()], window);
        threshold = c_.detector == DetectorKind::cfar ? c_.scale * z : c_.scale * z + c_.offset;
        if (!out.noise.empty()) out.noise[a * out.bins + i] = static_cast<float>(z);
      }
      if (!out.threshold.empty()) out.threshold[a * out.bins + i] = static_cast<float>(threshold);
      if (row.value(i) > threshold) emit(out, a, i, row);
    }
  }

  // CFEAR's k-strongest: the k largest cells of the azimuth with value >= z_min,
  // ordered by stored value, ties toward the farther bin; emitted by bin.
  template <class T, class Row>
  void kstrongest_row(const ScanView<T>& scan, std::size_t a, const Row& row, Detections& out) {
    candidates_.clear();
    for (std::size_t i = 0; i < scan.bins; ++i) {
      if (!in_range_gate(scan, i)) continue;
      if (!out.threshold.empty()) out.threshold[a * out.bins + i] = static_cast<float>(c_.z_min);
      if (row.value(i) >= c_.z_min) candidates_.push_back({static_cast<double>(row.rank_key(i)), i});
    }
    const std::size_t keep = std::min(candidates_.size(), static_cast<std::size_t>(c_.k));
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep),
                      candidates_.end(), [](const Candidate& x, const Candidate& y) {
                        return x.key != y.key ? x.key > y.key : x.bin > y.bin;
                      });
    std::sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(keep),
              [](const Candidate& x, const Candidate& y) { return x.bin < y.bin; });
    for (std::size_t j = 0; j < keep; ++j) emit(out, a, candidates_[j].bin, row);
  }

  struct Candidate {
    double key;
    std::size_t bin;
  };

  DetectorConfig c_;
  std::vector<Estimator> estimators_;  ///< by number of training cells
  std::vector<std::uint64_t> prefix_;
  std::vector<double> mapped_;
  std::vector<std::uint8_t> window_u8_;
  std::vector<double> window_f64_;
  std::vector<Candidate> candidates_;
};

class ScalarBackend final : public Backend {
 public:
  std::string_view name() const noexcept override { return "scalar"; }
  std::string describe() const override {
    return "scalar reference (portable C++, the test oracle)";
  }
  bool supported() const noexcept override { return true; }
  std::unique_ptr<Kernel> make_kernel(const DetectorConfig& config) const override {
    return std::make_unique<ScalarKernel>(config);
  }
};

}  // namespace

const Backend& scalar_backend() {
  static const ScalarBackend backend;
  return backend;
}

}  // namespace bfar
