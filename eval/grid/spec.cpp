#include "bfar/eval/grid/spec.hpp"

#include <algorithm>
#include <cmath>

#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar::eval {
namespace {

// Every value finite, within its range, and listed once (a repeated value
// would make two jobs with the same key).
void check_list(const std::vector<double>& values, const std::string& field, bool pfa) {
  if (values.empty()) throw ConfigError(field, "", "the list is empty: give at least one value");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v)) throw ConfigError(field, number_text(v), "must be finite");
    if (pfa && !(v > 0.0 && v <= 1.0))
      throw ConfigError(field, number_text(v), "must be in (0, 1] (a probability bound)");
    if (!pfa && v < 0.0)
      throw ConfigError(field, number_text(v),
                        field == "a" ? "must be >= 0 (a negative scale lowers the threshold "
                                       "below the offset and bounds nothing)"
                                     : "must be >= 0 (with b < 0, Pfa_ub is no longer an upper "
                                       "bound of the false-alarm rate)");
    for (std::size_t j = 0; j < i; ++j)
      if (values[j] == v) throw ConfigError(field, number_text(v), "is listed twice");
  }
}

WindowCells full_window(const DetectorConfig& c) { return WindowCells{c.train, c.train}; }

Convention convention_of(PfaConvention c) {
  // paper: the Pfa_ub label reads a in the sum convention (see the header).
  return c == PfaConvention::paper ? Convention::sum : Convention::mean;
}

}  // namespace

std::string_view to_string(GridMetric metric) noexcept {
  switch (metric) {
    case GridMetric::trans: return "trans";
    case GridMetric::rot: return "rot";
    case GridMetric::ate: return "ate";
  }
  return "trans";
}

GridMetric parse_grid_metric(std::string_view text, std::string_view field) {
  for (GridMetric m : {GridMetric::trans, GridMetric::rot, GridMetric::ate})
    if (text == to_string(m)) return m;
  throw ConfigError(std::string(field), std::string(text), "unknown metric (trans, rot or ate)");
}

std::string metric_label(GridMetric metric) {
  switch (metric) {
    case GridMetric::trans: return "translation drift [%]";
    case GridMetric::rot: return "rotation drift [deg/100 m]";
    case GridMetric::ate: return "ATE [m]";
  }
  return "";
}

std::string_view to_string(PfaConvention convention) noexcept {
  return convention == PfaConvention::paper ? "paper" : "exact";
}

PfaConvention parse_pfa_convention(std::string_view text, std::string_view field) {
  if (text == "exact") return PfaConvention::exact;
  if (text == "paper") return PfaConvention::paper;
  throw ConfigError(std::string(field), std::string(text), "unknown convention (exact or paper)");
}

DetectorConfig GridSpec::paper_window() {
  DetectorConfig c;
  c.detector = DetectorKind::bfar;
  c.estimator = EstimatorKind::ca;
  c.train = 10;
  c.guard = 2;
  c.domain = Domain::amplitude;
  return c;
}

void validate(const GridSpec& spec) {
  if (spec.detector.detector != DetectorKind::bfar)
    throw ConfigError("detector", std::string(to_string(spec.detector.detector)),
                      "the grid searches BFAR's (a, b); the detector must be bfar");
  bfar::validate(spec.detector);
  if (!spec.a.empty() && !spec.pfa_ub.empty())
    throw ConfigError("a", "", "give either a list of a or a list of pfa_ub, not both");
  if (spec.a.empty() && spec.pfa_ub.empty())
    throw ConfigError("a", "", "the list is empty: give a list of a or a list of pfa_ub");
  if (spec.pfa_ub.empty()) check_list(spec.a, "a", false);
  else check_list(spec.pfa_ub, "pfa_ub", true);
  check_list(spec.b, "b", false);
}

double scale_for(const GridSpec& spec, double pfa_ub) {
  const WindowCells full = full_window(spec.detector);
  return scale_for_pfa_ub(estimator_at(spec.detector, full), full, pfa_ub,
                          convention_of(spec.pfa_convention));
}

double pfa_ub_of(const GridSpec& spec, double a) {
  const WindowCells full = full_window(spec.detector);
  return pfa_ub(estimator_at(spec.detector, full), full, a, convention_of(spec.pfa_convention));
}

std::vector<GridPoint> grid_points(const GridSpec& spec) {
  validate(spec);
  std::vector<GridPoint> points;
  const bool by_pfa = !spec.pfa_ub.empty();
  const std::size_t na = by_pfa ? spec.pfa_ub.size() : spec.a.size();
  points.reserve(na * spec.b.size());
  for (std::size_t i = 0; i < na; ++i) {
    const double a = by_pfa ? scale_for(spec, spec.pfa_ub[i]) : spec.a[i];
    for (double b : spec.b)
      points.push_back({a, b, by_pfa ? std::optional(spec.pfa_ub[i]) : std::nullopt});
  }
  return points;
}

DetectorConfig detector_at(const GridSpec& spec, const GridPoint& p) {
  DetectorConfig c = spec.detector;
  c.scale = p.a;
  c.offset = p.b;
  bfar::validate(c);
  return c;
}

std::string axis_label(const GridSpec& spec, bool pfa_ub_axis) {
  if (!pfa_ub_axis) return "a (scale on the mean of the training cells)";
  const int n = spec.detector.full_window_cells();
  const bool ca = spec.detector.estimator == EstimatorKind::ca;
  if (spec.pfa_convention == PfaConvention::paper)
    return ca ? "Pfa_ub = (1 + a)^-" + std::to_string(n) + " (paper's convention)"
              : "Pfa_ub, a read in the sum convention (paper's), n = " + std::to_string(n);
  return ca ? "Pfa_ub = (1 + a/" + std::to_string(n) + ")^-" + std::to_string(n) +
                  " (exponential noise, power domain)"
            : "Pfa_ub (exponential noise, power domain), n = " + std::to_string(n);
}

std::string describe_window(const DetectorConfig& d) {
  std::string text = "BFAR " + std::string(to_string(d.estimator));
  if (d.estimator == EstimatorKind::os) text += "(" + std::to_string(d.resolved_rank()) + ")";
  if (d.estimator == EstimatorKind::tm)
    text += "(" + std::to_string(d.trim_lo) + "," + std::to_string(d.trim_hi) + ")";
  return text + ", " + std::to_string(d.train) + " training + " + std::to_string(d.guard) +
         " guard cells per side, " + std::string(to_string(d.domain));
}

}  // namespace bfar::eval
