// bfar.Detector: DetectorConfig as keyword arguments, detect() on one scan
// and detect_batch() over many (BatchDetector), and bfar.backends().
//
// Detector and BatchDetector fix their OutputRequest at construction, so one
// of each is kept per request asked for (at most four) and reused; the GIL is
// released while they run, and a mutex keeps one call per object at a time
// (the C++ objects are not thread-safe).
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"
#include "bfar/detector/batch_detector.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"
#include "detector.hpp"
#include "scan.hpp"

namespace bfar::python {
namespace {

// What one call returns: arrays that own their memory; maps None unless asked.
struct PyDetections {
  nb::object mask, azimuth, bin, value;
  nb::object range_m = nb::none(), threshold = nb::none(), noise = nb::none();
  std::size_t count = 0;
};

// The mask is always computed (detect() returns it); the maps pick the slot.
int request_index(const OutputRequest& r) { return (r.threshold ? 1 : 0) + (r.noise ? 2 : 0); }

// Moves `out` into NumPy arrays (points split into columns).
PyDetections to_python(Detections&& out, std::optional<double> resolution, double range_offset) {
  const std::size_t n = out.points.size();
  std::vector<std::uint32_t> azimuth(n), bin(n);
  std::vector<float> value(n);
  for (std::size_t i = 0; i < n; ++i) {
    azimuth[i] = out.points[i].azimuth;
    bin[i] = out.points[i].bin;
    value[i] = out.points[i].value;
  }
  PyDetections r;
  r.count = n;
  r.mask = nb::cast(to_numpy(std::move(out.mask), {out.azimuths, out.bins}));
  if (resolution) {
    std::vector<double> range(n);
    for (std::size_t i = 0; i < n; ++i) range[i] = (bin[i] + 0.5) * *resolution + range_offset;
    r.range_m = nb::cast(to_numpy(std::move(range)));
  }
  r.azimuth = nb::cast(to_numpy(std::move(azimuth)));
  r.bin = nb::cast(to_numpy(std::move(bin)));
  r.value = nb::cast(to_numpy(std::move(value)));
  if (!out.threshold.empty())
    r.threshold = nb::cast(to_numpy(std::move(out.threshold), {out.azimuths, out.bins}));
  if (!out.noise.empty())
    r.noise = nb::cast(to_numpy(std::move(out.noise), {out.azimuths, out.bins}));
  return r;
}

// Python keyword names for the C++ fields where they differ (as the CLI does).
std::string python_field(const std::string& field) {
  static const std::map<std::string, std::string> names = {
      {"min_range_m", "min_range"}, {"max_range_m", "max_range"},
      {"trim_lo", "trim"},          {"trim_hi", "trim"}};
  const auto it = names.find(field);
  return it == names.end() ? field : it->second;
}

}  // namespace

DetectorConfig detector_config(const DetectorSettings& s) {
  try {
    DetectorConfig c;
    c.detector = parse_detector(s.detector);
    c.estimator = parse_estimator(s.estimator);
    c.domain = parse_domain(s.domain);
    c.train = s.train;
    c.guard = s.guard;
    c.min_train_cells = s.min_train_cells;
    c.rank = s.rank;
    c.trim_lo = s.trim.first;
    c.trim_hi = s.trim.second;
    c.offset = s.offset;
    c.k = s.k;
    c.z_min = s.z_min;
    c.min_range_m = s.min_range;
    if (s.max_range) c.max_range_m = *s.max_range;
    if (s.scale && s.pfa_ub)
      throw ConfigError("pfa_ub", number_text(*s.pfa_ub), "give scale or pfa_ub, not both");
    c.scale = s.scale.value_or(1.0);
    if (s.pfa_ub && c.uses_estimator()) {
      validate(c);  // the window must be valid before scale_for_pfa_ub uses it
      c.scale = scale_for_pfa_ub(c, *s.pfa_ub);
    }
    validate(c);
    return c;
  } catch (const ConfigError& e) {
    throw ConfigError(python_field(e.field()), e.value(), e.reason());
  }
}

class PyDetector {
 public:
  PyDetector(const DetectorSettings& settings, std::optional<std::string> backend)
      : config_(detector_config(settings)), backend_name_(backend.value_or("")) {
    detector({true});  // a BackendError now, not at the first detect()
  }

  const DetectorConfig& config() const noexcept { return config_; }
  std::string backend_name() { return std::string(detector({true}).backend().name()); }
  std::string describe() const { return "bfar.Detector(" + bfar::describe(config_) + ")"; }

  PyDetections detect(nb::handle scan, std::optional<double> resolution, bool want_threshold,
                      bool want_noise) {
    const OutputRequest request{true, want_threshold, want_noise};
    ScanInput input = scan_input(scan, resolution, "scan");
    check_gate(input.resolution);
    Detections out;
    {
      nb::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      Detector& d = detector(request);
      std::visit([&](const auto& view) { d.detect(view, out); }, input.view);
    }
    return to_python(std::move(out), input.resolution, input.range_offset_m);
  }

  std::vector<PyDetections> detect_batch(nb::handle scans, std::optional<double> resolution,
                                         int threads, bool want_threshold, bool want_noise) {
    const OutputRequest request{true, want_threshold, want_noise};
    BatchInput input = batch_input(scans, resolution);
    check_gate(input.resolution);
    std::vector<Detections> outs;
    {
      nb::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      BatchDetector& b = batch(request, threads);
      if (input.is_float) b.detect(std::span<const ScanViewF32>(input.f32), outs);
      else b.detect(std::span<const ScanViewU8>(input.u8), outs);
    }
    std::vector<PyDetections> result;
    result.reserve(outs.size());
    for (auto& out : outs) result.push_back(to_python(std::move(out), input.resolution, input.range_offset_m));
    return result;
  }

 private:
  // A range gate in metres means nothing without the bin size.
  void check_gate(const std::optional<double>& resolution) const {
    if (!resolution && (config_.min_range_m > 0.0 || std::isfinite(config_.max_range_m)))
      throw ConfigError("resolution", "None", "min_range / max_range need the bin size in metres");
  }

  Detector& detector(const OutputRequest& request) {
    auto& slot = detectors_[request_index(request)];
    if (!slot) {
      slot = backend_name_.empty() ? std::make_unique<Detector>(config_, request)
                                   : std::make_unique<Detector>(config_, backend_name_, request);
    }
    return *slot;
  }

  BatchDetector& batch(const OutputRequest& request, int threads) {
    auto& slot = batches_[request_index(request)];
    if (!slot || slot->second != threads) {
      auto made = backend_name_.empty()
                      ? std::make_unique<BatchDetector>(config_, request, threads)
                      : std::make_unique<BatchDetector>(config_, backend_name_, request, threads);
      slot.emplace(std::move(made), threads);
    }
    return *slot->first;
  }

  DetectorConfig config_;
  std::string backend_name_;
  std::array<std::unique_ptr<Detector>, 4> detectors_;
  std::array<std::optional<std::pair<std::unique_ptr<BatchDetector>, int>>, 4> batches_;
  std::mutex mutex_;
};

const DetectorConfig& config_of(nb::handle detector) {
  return nb::cast<PyDetector&>(detector).config();
}

void bind_detector(nb::module_& m) {
  nb::class_<PyDetections>(m, "Detections",
                           "Result of Detector.detect: mask (uint8, azimuths x bins), the "
                           "detected cells as columns azimuth, bin (uint32), value (float32, the "
                           "stored value) and range_m (float64, None without a resolution), "
                           "ordered by azimuth then bin, and the threshold / noise maps "
                           "(float32, NaN where nothing was tested) when asked for, else None.")
      .def_ro("mask", &PyDetections::mask)
      .def_ro("azimuth", &PyDetections::azimuth)
      .def_ro("bin", &PyDetections::bin)
      .def_ro("value", &PyDetections::value)
      .def_ro("range_m", &PyDetections::range_m)
      .def_ro("threshold", &PyDetections::threshold)
      .def_ro("noise", &PyDetections::noise)
      .def("__len__", [](const PyDetections& d) { return d.count; })
      .def("__repr__", [](const PyDetections& d) {
        return "bfar.Detections(" + std::to_string(d.count) + " points)";
      });

  nb::class_<PyDetector>(m, "Detector",
                         "A detector (core/detector_config.hpp), built and validated once.\n\n"
                         "Keyword arguments are DetectorConfig's fields and the CLI's detector "
                         "options: detector bfar|cfar|kstrongest|fixed, estimator ca|go|so|os|tm, "
                         "train and guard cells per side, min_train_cells, rank (OS), trim=(lo, "
                         "hi) (TM), scale a (mean convention) or pfa_ub (sets a from the "
                         "false-alarm bound), offset b, domain raw|amplitude|power, k and z_min "
                         "(kstrongest), min_range / max_range in metres, and backend (None: "
                         "BFAR_BACKEND or the best supported). Raises ConfigError or "
                         "BackendError.")
      .def(
          "__init__",
          [](PyDetector* self, std::string detector, std::string estimator, int train, int guard,
             std::optional<int> min_train_cells, std::optional<int> rank, std::pair<int, int> trim,
             std::optional<double> scale, std::optional<double> pfa_ub, double offset,
             std::string domain, int k, double z_min, double min_range,
             std::optional<double> max_range, std::optional<std::string> backend) {
            DetectorSettings s{detector, estimator, domain,  train,  guard,    min_train_cells,
                               rank,     trim,      scale,   pfa_ub, offset,   k,
                               z_min,    min_range, max_range};
            new (self) PyDetector(s, backend);
          },
          nb::arg("detector") = "bfar", nb::kw_only(), nb::arg("estimator") = "ca",
          nb::arg("train") = 20, nb::arg("guard") = 2, nb::arg("min_train_cells") = nb::none(),
          nb::arg("rank") = nb::none(), nb::arg("trim") = std::pair<int, int>{0, 0},
          nb::arg("scale") = nb::none(), nb::arg("pfa_ub") = nb::none(), nb::arg("offset") = 0.0,
          nb::arg("domain") = "raw", nb::arg("k") = 12, nb::arg("z_min") = 55.0,
          nb::arg("min_range") = 0.0, nb::arg("max_range") = nb::none(),
          nb::arg("backend") = nb::none())
      .def("detect", &PyDetector::detect, nb::arg("scan"), nb::arg("resolution") = nb::none(),
           nb::arg("want_threshold") = false, nb::arg("want_noise") = false,
           "Detects on one scan: a 2-D uint8 or float32 array (rows = azimuths), read in place "
           "(rows must be contiguous; other dtypes raise TypeError), or a bfar.Scan (its "
           "resolution, angles and valid flags are used). resolution: metres per bin, for "
           "range_m and the range gate. Releases the GIL. Returns Detections.")
      .def("detect_batch", &PyDetector::detect_batch, nb::arg("scans"),
           nb::arg("resolution") = nb::none(), nb::arg("threads") = 0,
           nb::arg("want_threshold") = false, nb::arg("want_noise") = false,
           "Detects on many scans at once (BatchDetector): a 3-D array (scans, azimuths, bins) or "
           "a list of 2-D arrays or bfar.Scan of one dtype, in parallel over `threads` (0: "
           "BFAR_THREADS or all cores). Results equal detect() scan by scan. Returns a list.")
      .def_prop_ro("backend", &PyDetector::backend_name, "The backend's name.")
      .def_prop_ro("scale", [](const PyDetector& d) { return d.config().scale; },
                   "a (mean convention), also when set through pfa_ub.")
      .def("__repr__", &PyDetector::describe);

  m.def(
      "backends",
      []() {
        std::string active;
        try {
          active = std::string(active_backend().name());
        } catch (const BackendError&) {  // a bad BFAR_BACKEND: nothing is active
        }
        std::vector<std::tuple<std::string, bool, bool, std::string>> rows;
        for (const Backend* b : compiled_backends()) {
          std::string description = b->describe();
          if (!b->supported() && !b->unsupported_reason().empty())
            description += " (" + b->unsupported_reason() + ")";
          rows.emplace_back(std::string(b->name()), b->supported(), b->name() == active,
                            description);
        }
        return rows;
      },
      "Every compiled backend, best first, as (name, supported, active, description).");
}

}  // namespace bfar::python
