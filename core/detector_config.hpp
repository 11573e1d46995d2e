// DetectorConfig: every detector behind the one API, and its validation.
//
// Window (docs/architecture.md, *Conventions*): for a cell under test (CUT) at bin i of one
// azimuth, `guard` cells on each side are skipped, then up to `train` cells on each side are
// training cells. Windows never wrap across azimuths or around range: near the ends of the range
// axis the window is truncated and the estimate uses only the cells that exist (n_eff = n_left +
// n_right). A CUT whose window has fewer than `min_train_cells` training cells is not tested.
//
// Noise estimate Z (in the detector's domain):
//   ca  mean of the training cells
//   go  greater of the two one-sided means (one side empty: the other side)
//   so  smaller of the two one-sided means (one side empty: the other side)
//   os  the rank-th smallest training cell (1-based)
//   tm  mean after dropping the trim_lo smallest and trim_hi largest cells
// In truncated windows OS and TM keep their quantiles: rank and trims are
// rescaled to n_eff by effective_rank() / effective_trim() (window.hpp).
//
// Test: a cell is a detection when x > T (strict), with
//   bfar        T = scale * Z + offset           (paper eq. for T = aZ + b)
//   cfar        T = scale * Z                    (offset must be 0)
//   fixed       T = offset                       (no estimate)
//   kstrongest  per azimuth the k largest cells with value >= z_min,
//               ordered by stored value, ties toward the farther bin.
// `scale` multiplies the *mean-convention* estimate; see threshold_math.hpp
// for the sum convention the paper's formulas use.
//
// Domain: the stored values x are mapped before estimation and test: raw (x),
// amplitude (10^(x/40)) or power (10^(x/20)); scale, offset and z_min are in
// that domain's units. For uint8 scans the mapped values are fixed point
// (domain.hpp) so that window sums are exact integers on every backend.
//
// Range gate: only CUTs whose bin centre lies in [min_range_m, max_range_m]
// are tested; every bin of the row may still serve as a training cell.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace bfar {

enum class DetectorKind { bfar, cfar, kstrongest, fixed };
enum class EstimatorKind { ca, go, so, os, tm };
enum class Domain { raw, amplitude, power };

std::string_view to_string(DetectorKind kind) noexcept;
std::string_view to_string(EstimatorKind kind) noexcept;
std::string_view to_string(Domain domain) noexcept;

/// Parse the lower-case names above; throw ConfigError naming `field` otherwise.
DetectorKind parse_detector(std::string_view text, std::string_view field = "detector");
EstimatorKind parse_estimator(std::string_view text, std::string_view field = "estimator");
Domain parse_domain(std::string_view text, std::string_view field = "domain");

/// Largest accepted `train` (per side): keeps fixed-point window sums in 64 bits.
inline constexpr int kMaxTrainPerSide = 1024;

struct DetectorConfig {
  DetectorKind detector = DetectorKind::bfar;
  EstimatorKind estimator = EstimatorKind::ca;
  int train = 20;  ///< training cells per side
  int guard = 2;   ///< guard cells per side
  /// Fewest training cells (both sides together) for a CUT to be tested;
  /// unset means `train` (one full side).
  std::optional<int> min_train_cells;
  /// OS rank k (1-based) in the full window of 2*train cells; unset means
  /// ceil(3/4 * 2*train) (Rohling's usual choice).
  std::optional<int> rank;
  int trim_lo = 0;  ///< TM: smallest cells dropped (full window)
  int trim_hi = 0;  ///< TM: largest cells dropped (full window)
  double scale = 1.0;   ///< a, in the mean convention
  double offset = 0.0;  ///< b, in domain units
  Domain domain = Domain::raw;
  double min_range_m = 0.0;
  double max_range_m = std::numeric_limits<double>::infinity();
  int k = 12;           ///< kstrongest: cells kept per azimuth (CFEAR: 12)
  double z_min = 55.0;  ///< kstrongest: smallest value kept, in domain units

  /// Training cells in the full window: 2 * train.
  int full_window_cells() const noexcept { return 2 * train; }
  int resolved_min_train_cells() const noexcept { return min_train_cells.value_or(train); }
  int resolved_rank() const noexcept { return rank.value_or((3 * 2 * train + 3) / 4); }
  /// Whether the detector uses a noise estimate (bfar, cfar).
  bool uses_estimator() const noexcept {
    return detector == DetectorKind::bfar || detector == DetectorKind::cfar;
  }
};

/// Throws ConfigError naming the first invalid field, its value and why.
void validate(const DetectorConfig& config);

/// One line describing the config, e.g. "bfar ca train=20 guard=2 a=1 b=20 raw".
std::string describe(const DetectorConfig& config);

}  // namespace bfar
