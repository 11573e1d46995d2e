// The parameter grid of the paper's learning step (paper §IV): BFAR's
// T = a·Z + b over a list of scales a (or of false-alarm upper bounds) and a
// list of offsets b, and the metric the grid is judged by.
//
//   bfar::eval::GridSpec spec;
//   spec.pfa_ub = {1e-2, 1e-4, 9.5e-7};      // or spec.a = {0.5, 1, 2}
//   spec.pfa_convention = bfar::eval::PfaConvention::paper;
//   spec.b = {10, 20, 30};
//   spec.detector.train = 10;                // N = 20 training cells in all
//   for (const auto& p : bfar::eval::grid_points(spec)) bfar::eval::detector_at(spec, p);
//
// a is always the scale on the *mean* of the training cells (the detector's
// convention, core/detector_config.hpp). A Pfa_ub list is turned into a
// list of a in one of two ways (README "Threshold math and the paper's
// convention"):
//   exact  a = scale_for_pfa_ub(Z, full window, P): the a whose Pfa_ub, for
//          exponential noise in the power domain, is P (CA: (1 + a/n)^-n = P);
//   paper  a = scale_for_pfa_ub(Z, full window, P, sum): the a whose Pfa_ub
//          *read in the sum convention* is P (CA: (1 + a)^-n = P), applied to
//          the mean, as the paper did: its column a = 1 <-> 9.5e-7 is this
//          reading with n = 20 training cells (train = 10 per side).
// Neither is a physical Pfa on raw (log-compressed) counts; `exact` is one
// in the power domain, `paper` reproduces the paper's axis labels.
//
// Order: grid_points() lists the a axis (as given) outer, b (as given) inner.
//
// Errors: validate() and everything that validates throw
// ConfigError(field, value, reason) with field "a", "pfa_ub", "b", "metric"
// or a detector field ("train", "estimator", ...): an empty list, a negative
// or non-finite a or b, a Pfa_ub outside (0, 1], a value listed twice, both
// lists or neither given, a detector without a noise estimate. Pure values,
// thread-safe; nothing here allocates except the returned vectors/strings.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/core/detector_config.hpp"

namespace bfar::eval {

/// What a grid cell is judged by (smaller is better for all three).
enum class GridMetric {
  trans,  ///< KITTI translation drift, %
  rot,    ///< KITTI rotation drift, deg/100 m
  ate,    ///< ATE RMSE after SE(2) alignment, m
};

std::string_view to_string(GridMetric metric) noexcept;
/// "trans", "rot" or "ate"; ConfigError(field, text, ...) otherwise.
GridMetric parse_grid_metric(std::string_view text, std::string_view field = "metric");
/// Quantity and unit, for axes and colour bars: "translation drift [%]", ...
std::string metric_label(GridMetric metric);

/// How a Pfa_ub list maps to a (see the file comment).
enum class PfaConvention { exact, paper };
std::string_view to_string(PfaConvention convention) noexcept;
/// "exact" or "paper"; ConfigError(field, text, ...) otherwise.
PfaConvention parse_pfa_convention(std::string_view text,
                                   std::string_view field = "pfa_convention");

struct GridSpec {
  std::vector<double> a;       ///< scales (mean convention), each >= 0; or empty and ...
  std::vector<double> pfa_ub;  ///< ... false-alarm upper bounds in (0, 1]
  PfaConvention pfa_convention = PfaConvention::exact;
  std::vector<double> b;       ///< offsets, in the detector's domain units, each >= 0
  /// Estimator, window, domain, range gate of every cell; detector must be
  /// bfar; scale and offset are replaced by each cell's (a, b). Default: the
  /// paper's window, CA over 10 training + 2 guard cells per side, amplitude.
  DetectorConfig detector = paper_window();
  GridMetric metric = GridMetric::trans;

  /// BFAR, CA, train 10, guard 2, amplitude domain 10^(x/40): N = 20
  /// training cells in all (paper §IV). The domain is the authors' own
  /// implementation's (CFEAR-BFAR's AzimuthBFAR takes both the cell and the
  /// window mean to 10^(x/40)); the paper does not name one, but its b axis
  /// (5..60, "fixed level b = 40 gives the smallest ATE") only makes sense
  /// there: b = 40 is 64 raw counts, next to CFEAR's z_min = 60..70, whereas
  /// 40 raw counts sits inside Oxford's noise tail (99th percentile 73-76).
  static DetectorConfig paper_window();
};

/// One cell of the grid.
struct GridPoint {
  double a = 0.0;                ///< the scale the detector uses (mean convention)
  double b = 0.0;
  std::optional<double> pfa_ub;  ///< the Pfa_ub it came from (a Pfa_ub grid only)
};

/// Throws ConfigError as described in the file comment.
void validate(const GridSpec& spec);

/// Every cell, a axis outer, b inner (validates first).
std::vector<GridPoint> grid_points(const GridSpec& spec);

/// The a of `pfa_ub` under the spec's window, estimator and convention.
double scale_for(const GridSpec& spec, double pfa_ub);

/// The Pfa_ub of scale `a` under the spec's window, estimator and convention
/// (the inverse of scale_for): the value a heat map's x axis shows.
double pfa_ub_of(const GridSpec& spec, double a);

/// spec.detector with scale = p.a and offset = p.b (validated).
DetectorConfig detector_at(const GridSpec& spec, const GridPoint& p);

/// The x-axis label of a heat map over a ("a (scale on the mean ...)") or
/// over Pfa_ub ("Pfa_ub = (1 + a)^-20 (paper's convention)" and the like).
std::string axis_label(const GridSpec& spec, bool pfa_ub_axis);

/// The cells' detector without (a, b), e.g. "BFAR ca, 10 training + 2 guard
/// cells per side, raw" (OS rank and TM trims when used).
std::string describe_window(const DetectorConfig& detector);

}  // namespace bfar::eval
