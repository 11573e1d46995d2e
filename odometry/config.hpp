// OdometryConfig: every parameter of the CFEAR-style pipeline (docs/architecture.md, *Data flow*),
// its validation, and the published parameter sets as presets.
//
// Pipeline (Adolfsson et al., "CFEAR Radarodometry", IROS 2021, and "Lidar-
// level localization with radar? The CFEAR approach ...", T-RO 39(2) 2023):
//   detect (any detector of detector/) -> Cartesian points -> motion
//   compensation -> oriented surface points (grid r/f, radius r) ->
//   registration against the last s keyframes -> keyframe update ->
//   constant-velocity prediction.
//
// Where the preset values come from. The T-RO article's Table I lists the
// three configurations; its authors publish the exact parameter files of
// those runs (github.com/dan11003/CFEAR_Radarodometry_evaluation_public,
// 1_baseline_eval/.../pars.txt, "Parameters (pars.txt) - Tab. I" in its
// README). Read from those files (Oxford 10-12-32 runs; MulRan KAIST01 runs):
//
//   field                cfear1     cfear2     cfear3     source
//   detector             k-strongest k=12, k=12, k=40      pars.txt "k strongest"
//   z_min (raw counts)   60 (MulRan 70) 60 (MulRan 70) 60  pars.txt "z min"
//   min / max range      2.5 / 200 m for all               pars.txt "min/max distance"
//   r                    3.5        3.5        3          pars.txt "resolution r"
//   f                    1          1          1          pars.txt "resample factor f"
//   s (keyframes)        1          3          4          pars.txt "submap keyframes"
//   cost                 P2L        P2L        P2P        pars.txt "cost type"
//   loss, scale          Huber 0.1 for all                 pars.txt "loss type/limit"
//   intensity weighting  no (MulRan yes) no (MulRan yes) yes  pars.txt "weight intensity"
//   residual weights     combined (option 4) for all       pars.txt "Weight, 4"
//   keyframe after       1.5 m or 5 deg for all            pars.txt "min. sensor distance/rot."
//   motion compensation  on for all                        pars.txt "compensate"
//   reversed sweep       Oxford no, MulRan yes             pars.txt "radar reversed"
//
// Not in those tables, our choices (stated so nobody mistakes them for
// published values): the association distance (= r, as the papers describe
// the neighbourhood; the public code ignores r and uses a fixed radius), the
// normal-angle gate (30 deg, the value of the public code), the coarse first
// round (2x the distance, likewise), min points per cell (6), the
// ill-conditioning limit, the round/iteration counts and tolerances, and the
// minimum surface points / correspondences for a valid registration. The
// "combined" residual weight is our reading of T-RO §IV (similarity of the
// two surface points' sample counts + alignment of their normals +
// similarity of their planarity), not checked against the published code.
// Boreas: the CFEAR authors ran the original (Oxford) parameter set on it
// (arXiv 2404.01781); its sweep direction is not confirmed here (false).
//
// Errors: validate() and the parsers throw bfar::ConfigError(field, value,
// reason); preset() throws ConfigError("preset" or "dataset", name, ...).
// Threads: plain values, no shared state. Nothing here allocates except
// the strings of error messages.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "bfar/core/detector_config.hpp"

namespace bfar::odometry {

/// Registration residual (docs/architecture.md, *Data flow*).
enum class CostKind {
  p2l,  ///< point to line: n_q . (R p + t - q), 1 residual
  p2d,  ///< point to distribution: U (R p + t - q), U^T U = Sigma_q^-1, 2 residuals
  p2p,  ///< point to point: R p + t - q, 2 residuals
};

/// Robust loss rho(s) of the squared residual norm s.
enum class LossKind { none, huber, cauchy };

/// Residual weights w_ij between source surface point i and target j.
enum class ResidualWeighting {
  uniform,    ///< 1
  count,      ///< min(N_i, N_j) / max(N_i, N_j): similar sample counts
  direction,  ///< n_i . n_j (both oriented towards their sensor)
  planarity,  ///< min(P_i, P_j) / max(P_i, P_j), P = 1 - lambda_min / lambda_max
  combined,   ///< count + direction + planarity (CFEAR option 4)
};

std::string_view to_string(CostKind kind) noexcept;
std::string_view to_string(LossKind kind) noexcept;
std::string_view to_string(ResidualWeighting kind) noexcept;

/// Parse the lower-case names above; ConfigError naming `field` otherwise.
CostKind parse_cost(std::string_view text, std::string_view field = "cost");
LossKind parse_loss(std::string_view text, std::string_view field = "loss");
ResidualWeighting parse_weighting(std::string_view text, std::string_view field = "weighting");

/// CFEAR's filter: per azimuth the k strongest bins with value >= z_min
/// (raw counts), through the one detector API.
DetectorConfig kstrongest_detector(int k, double z_min);

// The settings of each stage, used as is by that stage (no copies under
// other names): FeatureExtractor takes FeatureSettings, SurfaceExtractor
// SurfaceSettings, Registration RegistrationSettings, the keyframe window
// and policy KeyframeSettings. OdometryConfig is just the four together.

/// Detection, Cartesian points and their timing (features.hpp), and the
/// motion compensation of those points (motion_compensation.hpp).
struct FeatureSettings {
  /// Any detector of detector/ (BFAR, CA-CFAR, k-strongest, fixed). Its range
  /// gate is intersected with [min_range_m, max_range_m] (detector_config()).
  DetectorConfig detector = kstrongest_detector(40, 60.0);
  /// Backend name for the detector ("scalar", "avx2", ...); empty means the
  /// active backend (BFAR_BACKEND or the best supported one).
  std::string backend;
  double min_range_m = 2.5;    ///< points nearer are dropped (blind zone, own vehicle)
  double max_range_m = 200.0;  ///< points farther are dropped; must be finite
  /// Mirror the sweep (angle -> -angle): for sensors whose encoder turns the
  /// other way than the dataset's vehicle frame (CFEAR "radar reversed").
  /// Applied to the angles of the scan view as given.
  bool reverse_sweep = false;
  /// Undo the skew of a scan taken while moving, with the current velocity
  /// estimate and the per-azimuth timestamps (no effect without timestamps).
  bool motion_compensation = true;
  /// Replace the recorded per-azimuth times by their least-squares line in
  /// the azimuth index (features.hpp: recorded Navtech stamps are bursty
  /// host arrival times; the antenna turns at a constant rate).
  bool fit_azimuth_times = true;
};

/// Oriented surface points (surface_points.hpp).
struct SurfaceSettings {
  double grid_resolution_m = 3.0;  ///< r: neighbourhood radius
  double resample_factor = 1.0;    ///< f: sampling grid of side r / f
  /// The sampling grid of a keyframe's surface points, side r / this; 0: f
  /// (CFEAR: a scan's one set of surface points later serves as the
  /// keyframe). A denser keyframe grid gives a point-to-point residual a
  /// target nearer along the surface (README, *Odometry*); the scan's own
  /// points, the registration's sources, stay on the grid of f.
  double keyframe_resample_factor = 0.0;
  int min_points_per_cell = 6;     ///< fewer neighbours within r: no surface point
  bool intensity_weighting = true; ///< weight mean and covariance by the detection value
  /// Reject a neighbourhood whose covariance has lambda_max / lambda_min
  /// above this (degenerate spread; its inverse would be meaningless).
  double max_condition_number = 1e5;
};

/// The settings a keyframe's surface points are extracted with: `surface`
/// with keyframe_resample_factor as its resample_factor when one is set.
SurfaceSettings keyframe_surface_settings(const SurfaceSettings& surface) noexcept;
/// Whether keyframes get surface points of their own (a keyframe factor other than f).
bool keyframes_resampled(const SurfaceSettings& surface) noexcept;

/// Registration against the keyframe window (registration.hpp).
struct RegistrationSettings {
  CostKind cost = CostKind::p2p;
  LossKind loss = LossKind::huber;
  double loss_scale = 0.1;  ///< Huber delta / Cauchy c, in residual units (m for P2P/P2L)
  ResidualWeighting weighting = ResidualWeighting::combined;
  /// Largest distance between a source surface point (at the current
  /// estimate) and its target in a keyframe; also the keyframes' index cell.
  double association_distance_m = 3.0;
  /// The first round associates within factor * association_distance_m
  /// (coarse to fine); 1 disables it.
  double coarse_association_factor = 2.0;
  /// Largest angle between a source normal and its target's normal.
  double normal_angle_gate_deg = 30.0;
  int max_rounds = 4;       ///< re-association rounds (associate, then solve)
  int max_iterations = 10;  ///< solver (Levenberg-Marquardt) steps per round
  /// The solver stops a round when a step changes the cost by less than
  /// this fraction of it (1e-6 spends many iterations on the near-L1 Huber
  /// tail).
  double solver_function_tolerance = 1e-4;
  /// A fine round that moves the pose less than this has settled: stop.
  double round_tolerance_m = 5e-3;
  double round_tolerance_rad = 5e-4;
  /// Fewer in a scan: it is degenerate (prediction), and it does not become
  /// a keyframe.
  int min_surface_points = 10;
  int min_correspondences = 10;  ///< fewer in a round: registration fails (prediction)
};

/// The keyframe window and when a scan joins it (keyframes.hpp).
struct KeyframeSettings {
  int window_size = 4;               ///< s: keyframes registered against jointly
  double keyframe_distance_m = 1.5;  ///< new keyframe after moving this far ...
  double keyframe_angle_deg = 5.0;   ///< ... or turning this much since the last one
};

struct OdometryConfig {
  FeatureSettings features;
  SurfaceSettings surface;
  RegistrationSettings registration;
  KeyframeSettings keyframes;
};

/// The published parameter sets: "cfear1", "cfear2", "cfear3" (see the
/// table above), for `dataset` "oxford" (default), "mulran" or "boreas".
/// Throws ConfigError("preset", name, ...) or ConfigError("dataset", ...).
OdometryConfig preset(std::string_view name, std::string_view dataset = "oxford");

/// CFEAR's Table I parameters set on top of a preset, and the keyframes' own
/// sampling grid (the CLI's --grid-res, --resample, --keyframe-resample,
/// --keyframes, --cost; Python's keywords grid_resolution_m,
/// resample_factor, keyframe_resample_factor, window_size, cost): each
/// given value replaces the preset's. The published presets use f = 1; a
/// denser sampling grid averages away part of the surface points'
/// dependence on where the grid's cells fall, measured on six simulated 2 km
/// drives as 12-37 % less per-pair error at 1.2-3.3x the odometry's time
/// (README, *Odometry*).
struct PresetOverrides {
  std::optional<double> grid_resolution_m;  ///< r; also the association distance, as in every preset
  std::optional<double> resample_factor;    ///< f
  std::optional<double> keyframe_resample_factor;  ///< SurfaceSettings::keyframe_resample_factor
  std::optional<int> window_size;           ///< s, keyframes registered against
  std::optional<CostKind> cost;
};

/// `config` with the given overrides, validated: throws ConfigError naming
/// the config field (grid_resolution_m, resample_factor,
/// keyframe_resample_factor, window_size) that is invalid, and leaves
/// `config` unchanged then.
void apply(const PresetOverrides& overrides, OdometryConfig& config);

/// Throw ConfigError naming the first invalid field (the member's own name
/// within its settings, e.g. "grid_resolution_m" or "loss_scale", or the
/// detector's own field), its value and why. validate(OdometryConfig)
/// checks the four settings in the order features, surface, registration,
/// keyframes.
void validate(const FeatureSettings& features);
void validate(const SurfaceSettings& surface);
void validate(const RegistrationSettings& registration);
void validate(const KeyframeSettings& keyframes);
void validate(const OdometryConfig& config);

/// The detector config the pipeline runs: features.detector with its range
/// gate intersected with [min_range_m, max_range_m].
DetectorConfig detector_config(const FeatureSettings& features);

/// One line, e.g. "cost=p2p loss=huber(0.1) r=3 f=1 s=4 ...", for logs.
std::string describe(const OdometryConfig& config);

}  // namespace bfar::odometry
