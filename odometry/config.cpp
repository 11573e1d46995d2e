#include "bfar/odometry/config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bfar/core/error.hpp"

namespace bfar::odometry {

namespace {

[[noreturn]] void fail(std::string_view field, double value, std::string_view reason) {
  throw ConfigError(std::string(field), number_text(value), std::string(reason));
}

void require_positive(std::string_view field, double value) {
  if (!std::isfinite(value) || value <= 0.0) fail(field, value, "must be positive and finite");
}

void require_at_least(std::string_view field, int value, int minimum) {
  if (value < minimum) {
    fail(field, value, "must be at least " + std::to_string(minimum));
  }
}

template <class Enum, std::size_t N>
Enum parse_name(std::string_view text, std::string_view field,
                const std::pair<std::string_view, Enum> (&names)[N]) {
  std::string expected;
  for (const auto& [name, value] : names) {
    if (name == text) return value;
    expected += expected.empty() ? "" : ", ";
    expected += name;
  }
  throw ConfigError(std::string(field), std::string(text), "expected one of " + expected);
}

constexpr std::pair<std::string_view, CostKind> kCosts[] = {
    {"p2l", CostKind::p2l}, {"p2d", CostKind::p2d}, {"p2p", CostKind::p2p}};
constexpr std::pair<std::string_view, LossKind> kLosses[] = {
    {"none", LossKind::none}, {"huber", LossKind::huber}, {"cauchy", LossKind::cauchy}};
constexpr std::pair<std::string_view, ResidualWeighting> kWeightings[] = {
    {"uniform", ResidualWeighting::uniform},
    {"count", ResidualWeighting::count},
    {"direction", ResidualWeighting::direction},
    {"planarity", ResidualWeighting::planarity},
    {"combined", ResidualWeighting::combined}};

template <class Enum, std::size_t N>
std::string_view name_of(Enum value, const std::pair<std::string_view, Enum> (&names)[N]) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return "?";
}

}  // namespace

std::string_view to_string(CostKind kind) noexcept { return name_of(kind, kCosts); }
std::string_view to_string(LossKind kind) noexcept { return name_of(kind, kLosses); }
std::string_view to_string(ResidualWeighting kind) noexcept { return name_of(kind, kWeightings); }

CostKind parse_cost(std::string_view text, std::string_view field) {
  return parse_name(text, field, kCosts);
}
LossKind parse_loss(std::string_view text, std::string_view field) {
  return parse_name(text, field, kLosses);
}
ResidualWeighting parse_weighting(std::string_view text, std::string_view field) {
  return parse_name(text, field, kWeightings);
}

DetectorConfig kstrongest_detector(int k, double z_min) {
  DetectorConfig config;
  config.detector = DetectorKind::kstrongest;
  config.k = k;
  config.z_min = z_min;
  config.domain = Domain::raw;
  return config;
}

OdometryConfig preset(std::string_view name, std::string_view dataset) {
  // Values and their sources: see the table in config.hpp.
  const bool oxford = dataset == "oxford";
  const bool mulran = dataset == "mulran";
  const bool boreas = dataset == "boreas";
  if (!oxford && !mulran && !boreas) {
    throw ConfigError("dataset", std::string(dataset), "expected oxford, mulran or boreas");
  }
  OdometryConfig c;  // shared values: 2.5-200 m, Huber 0.1, combined weights, 1.5 m / 5 deg
  if (name == "cfear1" || name == "cfear2") {
    c.features.detector = kstrongest_detector(12, mulran ? 70.0 : 60.0);
    c.surface.grid_resolution_m = 3.5;
    c.registration.cost = CostKind::p2l;
    c.surface.intensity_weighting = mulran;
    c.keyframes.window_size = name == "cfear1" ? 1 : 3;
  } else if (name == "cfear3") {
    c.features.detector = kstrongest_detector(40, 60.0);
    c.surface.grid_resolution_m = 3.0;
    c.registration.cost = CostKind::p2p;
    c.surface.intensity_weighting = true;
    c.keyframes.window_size = 4;
  } else {
    throw ConfigError("preset", std::string(name), "expected cfear1, cfear2 or cfear3");
  }
  c.surface.resample_factor = 1.0;
  c.registration.association_distance_m = c.surface.grid_resolution_m;
  c.features.reverse_sweep = mulran;
  return c;
}

void validate(const FeatureSettings& c) {
  if (!std::isfinite(c.min_range_m) || c.min_range_m < 0.0) {
    fail("min_range_m", c.min_range_m, "must be finite and >= 0");
  }
  require_positive("max_range_m", c.max_range_m);
  if (c.max_range_m <= c.min_range_m) {
    fail("max_range_m", c.max_range_m, "must exceed min_range_m = " + number_text(c.min_range_m));
  }
  // The detector as the pipeline runs it, range gate included.
  validate(detector_config(c));
}

void validate(const SurfaceSettings& c) {
  require_positive("grid_resolution_m", c.grid_resolution_m);
  if (!std::isfinite(c.resample_factor) || c.resample_factor < 1.0 || c.resample_factor > 16.0) {
    fail("resample_factor", c.resample_factor, "must be in [1, 16]");
  }
  // A keyframe grid of its own is at least as fine as the scan's: a sparser
  // keyframe than the scan that made it would undercut min_surface_points.
  const double kf = c.keyframe_resample_factor;
  if (!std::isfinite(kf) || (kf != 0.0 && (kf < c.resample_factor || kf > 16.0))) {
    fail("keyframe_resample_factor", kf,
         "must be 0 (resample_factor) or in [resample_factor = " + number_text(c.resample_factor) +
             ", 16]");
  }
  // The sampling grid must stay coarse enough for 32-bit cell coordinates
  // over the whole range (and for a sane number of cells).
  if (c.grid_resolution_m / c.resample_factor < 0.05) {
    fail("grid_resolution_m", c.grid_resolution_m,
         "r / resample_factor must be at least 0.05 m");
  }
  if (c.grid_resolution_m / std::max(kf, 1.0) < 0.05) {
    fail("keyframe_resample_factor", kf, "r / keyframe_resample_factor must be at least 0.05 m");
  }
  require_at_least("min_points_per_cell", c.min_points_per_cell, 3);
  if (!std::isfinite(c.max_condition_number) || c.max_condition_number <= 1.0) {
    fail("max_condition_number", c.max_condition_number, "must be finite and > 1");
  }
}

void validate(const RegistrationSettings& c) {
  if (c.loss != LossKind::none) require_positive("loss_scale", c.loss_scale);
  require_positive("association_distance_m", c.association_distance_m);
  if (!std::isfinite(c.coarse_association_factor) || c.coarse_association_factor < 1.0 ||
      c.coarse_association_factor > 10.0) {
    fail("coarse_association_factor", c.coarse_association_factor, "must be in [1, 10]");
  }
  if (!std::isfinite(c.normal_angle_gate_deg) || c.normal_angle_gate_deg <= 0.0 ||
      c.normal_angle_gate_deg > 180.0) {
    fail("normal_angle_gate_deg", c.normal_angle_gate_deg, "must be in (0, 180]");
  }
  require_at_least("max_rounds", c.max_rounds, 1);
  require_at_least("max_iterations", c.max_iterations, 1);
  if (!std::isfinite(c.solver_function_tolerance) || c.solver_function_tolerance <= 0.0 ||
      c.solver_function_tolerance >= 1.0) {
    fail("solver_function_tolerance", c.solver_function_tolerance, "must be in (0, 1)");
  }
  require_positive("round_tolerance_m", c.round_tolerance_m);
  require_positive("round_tolerance_rad", c.round_tolerance_rad);
  require_at_least("min_surface_points", c.min_surface_points, 3);
  require_at_least("min_correspondences", c.min_correspondences, 3);
}

void validate(const KeyframeSettings& c) {
  require_at_least("window_size", c.window_size, 1);
  if (c.window_size > 64) fail("window_size", c.window_size, "must be at most 64");
  if (!std::isfinite(c.keyframe_distance_m) || c.keyframe_distance_m < 0.0) {
    fail("keyframe_distance_m", c.keyframe_distance_m, "must be finite and >= 0");
  }
  if (!std::isfinite(c.keyframe_angle_deg) || c.keyframe_angle_deg < 0.0) {
    fail("keyframe_angle_deg", c.keyframe_angle_deg, "must be finite and >= 0");
  }
}

void validate(const OdometryConfig& c) {
  validate(c.features);
  validate(c.surface);
  validate(c.registration);
  validate(c.keyframes);
}

SurfaceSettings keyframe_surface_settings(const SurfaceSettings& surface) noexcept {
  SurfaceSettings s = surface;
  if (surface.keyframe_resample_factor != 0.0) s.resample_factor = surface.keyframe_resample_factor;
  return s;
}

bool keyframes_resampled(const SurfaceSettings& surface) noexcept {
  return surface.keyframe_resample_factor != 0.0 &&
         surface.keyframe_resample_factor != surface.resample_factor;
}

void apply(const PresetOverrides& overrides, OdometryConfig& config) {
  OdometryConfig c = config;
  if (overrides.grid_resolution_m) {
    c.surface.grid_resolution_m = *overrides.grid_resolution_m;
    c.registration.association_distance_m = *overrides.grid_resolution_m;
  }
  if (overrides.resample_factor) c.surface.resample_factor = *overrides.resample_factor;
  if (overrides.keyframe_resample_factor)
    c.surface.keyframe_resample_factor = *overrides.keyframe_resample_factor;
  if (overrides.window_size) c.keyframes.window_size = *overrides.window_size;
  if (overrides.cost) c.registration.cost = *overrides.cost;
  validate(c.surface);
  validate(c.registration);
  validate(c.keyframes);
  config = c;
}

DetectorConfig detector_config(const FeatureSettings& features) {
  DetectorConfig d = features.detector;
  d.min_range_m = std::max(d.min_range_m, features.min_range_m);
  d.max_range_m = std::min(d.max_range_m, features.max_range_m);
  return d;
}

std::string describe(const OdometryConfig& config) {
  const FeatureSettings& f = config.features;
  const SurfaceSettings& s = config.surface;
  const RegistrationSettings& r = config.registration;
  const KeyframeSettings& k = config.keyframes;
  std::ostringstream out;
  out << bfar::describe(f.detector) << " range=[" << f.min_range_m << ", " << f.max_range_m
      << "] m r=" << s.grid_resolution_m << " f=" << s.resample_factor;
  if (keyframes_resampled(s)) out << " keyframe_f=" << s.keyframe_resample_factor;
  out << " s=" << k.window_size
      << " cost=" << to_string(r.cost) << " loss=" << to_string(r.loss) << "(" << r.loss_scale
      << ") weights=" << to_string(r.weighting)
      << " intensity_weighting=" << (s.intensity_weighting ? "on" : "off")
      << " association=" << r.association_distance_m << " m normal_gate=" << r.normal_angle_gate_deg
      << " deg compensation=" << (f.motion_compensation ? "on" : "off")
      << " keyframe=" << k.keyframe_distance_m << " m/" << k.keyframe_angle_deg << " deg"
      << " sweep=" << (f.reverse_sweep ? "reversed" : "as-given");
  if (!f.backend.empty()) out << " backend=" << f.backend;
  return out.str();
}

}  // namespace bfar::odometry
