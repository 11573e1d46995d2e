// The scalar reference backend: plain, obviously right code, the oracle that
// every faster backend is tested against. Speed is not its point; it uses
// prefix sums where they are natural (exact fixed-point sums for uint8).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bfar/core/backend.hpp"
#include "bfar/core/estimator_tables.hpp"
#include "bfar/core/reference_rows.hpp"
#include "bfar/cpu/cpu_backends.hpp"

namespace bfar::cpu {
namespace {

using reference::RowF32;
using reference::RowU8;

class ScalarKernel final : public Kernel {
 public:
  explicit ScalarKernel(const DetectorConfig& config)
      : c_(config), estimators_(reference::estimators_by_cells(config)) {}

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
        const double z = reference::estimate(row, w, estimators_[w.cells().total()], window);
        threshold = reference::threshold_of(c_, z);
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

}  // namespace bfar::cpu
