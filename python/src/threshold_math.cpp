// Threshold math (core/threshold_math.hpp) for every estimator and both
// conventions. The window is `train` cells per side unless `cells` =
// (left, right) gives a truncated one; rank and trim are the full window's
// (as in Detector) and are rescaled to `cells` the way the kernels do.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <string>
#include <utility>

#include "bfar/core/threshold_math.hpp"
#include "bindings.hpp"

namespace bfar::python {
namespace {

struct Window {
  Estimator estimator;
  WindowCells cells;
  Convention convention;
};

Window window(const std::string& estimator, int train, std::optional<int> rank,
              std::pair<int, int> trim, std::optional<std::pair<int, int>> cells,
              const std::string& convention) {
  DetectorConfig c;
  c.estimator = parse_estimator(estimator);
  c.train = train;
  c.rank = rank;
  c.trim_lo = trim.first;
  c.trim_hi = trim.second;
  validate(c);
  const WindowCells w = cells ? WindowCells{cells->first, cells->second} : WindowCells{train, train};
  return {estimator_at(c, w), w, parse_convention(convention)};
}

// The keyword arguments every function takes after its own.
#define BFAR_WINDOW_ARGS                                                                   \
  nb::kw_only(), nb::arg("estimator") = "ca", nb::arg("train") = 20,                        \
      nb::arg("rank") = nb::none(), nb::arg("trim") = std::pair<int, int>{0, 0},            \
      nb::arg("cells") = nb::none(), nb::arg("convention") = "mean"

using Cells = std::optional<std::pair<int, int>>;

}  // namespace

void bind_threshold_math(nb::module_& m) {
  m.def(
      "pfa_ub",
      [](double a, const std::string& est, int train, std::optional<int> rank,
         std::pair<int, int> trim, Cells cells, const std::string& conv) {
        const Window w = window(est, train, rank, trim, cells, conv);
        return pfa_ub(w.estimator, w.cells, a, w.convention);
      },
      nb::arg("scale"), BFAR_WINDOW_ARGS,
      "False-alarm upper bound E[exp(-a Z / mu)] (b = 0) for scale a in `convention` "
      "(\"mean\": the detector's; \"sum\": the paper's). The paper's Pfa_ub column is "
      "pfa_ub(a, estimator=\"ca\", train=10, convention=\"sum\").");
  m.def(
      "pfa",
      [](double a, double b, double noise_power, const std::string& est, int train,
         std::optional<int> rank, std::pair<int, int> trim, Cells cells, const std::string& conv) {
        const Window w = window(est, train, rank, trim, cells, conv);
        return pfa(w.estimator, w.cells, a, b, noise_power, w.convention);
      },
      nb::arg("scale"), nb::arg("offset"), nb::arg("noise_power"), BFAR_WINDOW_ARGS,
      "Pfa = pfa_ub(a) * exp(-b / noise_power); b and noise_power in power units.");
  m.def(
      "pd",
      [](double a, double b, double noise_power, double snr, const std::string& est, int train,
         std::optional<int> rank, std::pair<int, int> trim, Cells cells, const std::string& conv) {
        const Window w = window(est, train, rank, trim, cells, conv);
        return pd(w.estimator, w.cells, a, b, noise_power, snr, w.convention);
      },
      nb::arg("scale"), nb::arg("offset"), nb::arg("noise_power"), nb::arg("snr"),
      BFAR_WINDOW_ARGS, "Pd of a Swerling-I target of average SNR `snr` (linear, not dB).");
  m.def(
      "scale_for_pfa_ub",
      [](double target, const std::string& est, int train, std::optional<int> rank,
         std::pair<int, int> trim, Cells cells, const std::string& conv) {
        const Window w = window(est, train, rank, trim, cells, conv);
        return scale_for_pfa_ub(w.estimator, w.cells, target, w.convention);
      },
      nb::arg("target"), BFAR_WINDOW_ARGS,
      "The scale a >= 0 (in `convention`) with pfa_ub(a) == target, target in (0, 1].");
}

}  // namespace bfar::python
