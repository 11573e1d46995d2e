// OdometryConfig: the published presets, validation naming field and value,
// and the name parsers.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::odometry {
namespace {

TEST(OdometryConfig, DefaultsAreCfear3OnOxford) {
  const OdometryConfig defaults;
  const OdometryConfig cfear3 = preset("cfear3");
  EXPECT_EQ(describe(defaults), describe(cfear3));
  EXPECT_NO_THROW(validate(defaults));
}

TEST(OdometryConfig, PresetsMatchThePublishedParameterFiles) {
  const OdometryConfig c1 = preset("cfear1");
  EXPECT_EQ(c1.features.detector.detector, DetectorKind::kstrongest);
  EXPECT_EQ(c1.features.detector.k, 12);
  EXPECT_EQ(c1.features.detector.z_min, 60.0);
  EXPECT_EQ(c1.surface.grid_resolution_m, 3.5);
  EXPECT_EQ(c1.surface.resample_factor, 1.0);
  EXPECT_EQ(c1.keyframes.window_size, 1);
  EXPECT_EQ(c1.registration.cost, CostKind::p2l);
  EXPECT_EQ(c1.registration.loss, LossKind::huber);
  EXPECT_EQ(c1.registration.loss_scale, 0.1);
  EXPECT_FALSE(c1.surface.intensity_weighting);
  EXPECT_EQ(c1.registration.weighting, ResidualWeighting::combined);
  EXPECT_EQ(c1.features.min_range_m, 2.5);
  EXPECT_EQ(c1.features.max_range_m, 200.0);
  EXPECT_EQ(c1.keyframes.keyframe_distance_m, 1.5);
  EXPECT_EQ(c1.keyframes.keyframe_angle_deg, 5.0);
  EXPECT_TRUE(c1.features.motion_compensation);
  EXPECT_FALSE(c1.features.reverse_sweep);

  const OdometryConfig c2 = preset("cfear2");
  EXPECT_EQ(c2.keyframes.window_size, 3);
  EXPECT_EQ(c2.registration.cost, CostKind::p2l);
  EXPECT_EQ(c2.features.detector.k, 12);

  const OdometryConfig c3 = preset("cfear3");
  EXPECT_EQ(c3.features.detector.k, 40);
  EXPECT_EQ(c3.features.detector.z_min, 60.0);
  EXPECT_EQ(c3.surface.grid_resolution_m, 3.0);
  EXPECT_EQ(c3.keyframes.window_size, 4);
  EXPECT_EQ(c3.registration.cost, CostKind::p2p);
  EXPECT_TRUE(c3.surface.intensity_weighting);
  EXPECT_EQ(c3.registration.association_distance_m, 3.0);

  // MulRan: z_min 70 for CFEAR-1/2, intensity weighting on, reversed sweep.
  const OdometryConfig m1 = preset("cfear1", "mulran");
  EXPECT_EQ(m1.features.detector.z_min, 70.0);
  EXPECT_TRUE(m1.surface.intensity_weighting);
  EXPECT_TRUE(m1.features.reverse_sweep);
  EXPECT_EQ(preset("cfear3", "mulran").features.detector.z_min, 60.0);
  EXPECT_FALSE(preset("cfear3", "boreas").features.reverse_sweep);
  for (const char* name : {"cfear1", "cfear2", "cfear3"}) {
    for (const char* dataset : {"oxford", "mulran", "boreas"}) {
      EXPECT_NO_THROW(validate(preset(name, dataset))) << name << " " << dataset;
    }
  }
}

TEST(OdometryConfig, UnknownPresetOrDatasetIsAConfigError) {
  try {
    preset("cfear4");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "preset");
    EXPECT_EQ(e.value(), "cfear4");
  }
  try {
    preset("cfear1", "kitti");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "dataset");
    EXPECT_EQ(e.value(), "kitti");
  }
}

// `body` throws a ConfigError naming `field` and `value`; returns its
// message ("" when it threw none, a failure).
std::string expect_config_error(const std::function<void()>& body, const std::string& field,
                                const std::string& value) {
  try {
    body();
    ADD_FAILURE() << "no error for " << field << " = " << value;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field);
    EXPECT_EQ(e.value(), value);
    return e.what();
  }
  return "";
}

void expect_invalid(const std::function<void(OdometryConfig&)>& change, const std::string& field,
                    const std::string& value) {
  OdometryConfig c;
  change(c);
  const std::string what = expect_config_error([&] { validate(c); }, field, value);
  if (!what.empty()) {
    EXPECT_NE(what.find(field), std::string::npos);
  }
}

TEST(OdometryConfig, ValidateNamesTheFieldAndValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_invalid([](auto& c) { c.features.min_range_m = -1.0; }, "min_range_m", "-1");
  expect_invalid([&](auto& c) { c.features.max_range_m = inf; }, "max_range_m", "inf");
  expect_invalid([](auto& c) { c.features.max_range_m = 2.0; }, "max_range_m", "2");
  expect_invalid([](auto& c) { c.surface.grid_resolution_m = 0.0; }, "grid_resolution_m", "0");
  expect_invalid([](auto& c) { c.surface.grid_resolution_m = 0.01; }, "grid_resolution_m", "0.01");
  expect_invalid([](auto& c) { c.surface.resample_factor = 0.5; }, "resample_factor", "0.5");
  expect_invalid([](auto& c) { c.surface.min_points_per_cell = 2; }, "min_points_per_cell", "2");
  expect_invalid([](auto& c) { c.surface.max_condition_number = 1.0; }, "max_condition_number",
                 "1");
  expect_invalid([&](auto& c) { c.registration.loss_scale = nan; }, "loss_scale", "nan");
  expect_invalid([](auto& c) { c.registration.association_distance_m = -3.0; },
                 "association_distance_m", "-3");
  expect_invalid([](auto& c) { c.registration.coarse_association_factor = 0.5; },
                 "coarse_association_factor", "0.5");
  expect_invalid([](auto& c) { c.registration.normal_angle_gate_deg = 0.0; },
                 "normal_angle_gate_deg", "0");
  expect_invalid([](auto& c) { c.registration.max_rounds = 0; }, "max_rounds", "0");
  expect_invalid([](auto& c) { c.registration.max_iterations = 0; }, "max_iterations", "0");
  expect_invalid([](auto& c) { c.registration.solver_function_tolerance = 1.0; },
                 "solver_function_tolerance", "1");
  expect_invalid([](auto& c) { c.registration.round_tolerance_m = 0.0; }, "round_tolerance_m", "0");
  expect_invalid([](auto& c) { c.registration.min_surface_points = 1; }, "min_surface_points", "1");
  expect_invalid([](auto& c) { c.registration.min_correspondences = 0; }, "min_correspondences",
                 "0");
  expect_invalid([](auto& c) { c.keyframes.window_size = 0; }, "window_size", "0");
  expect_invalid([](auto& c) { c.keyframes.window_size = 65; }, "window_size", "65");
  expect_invalid([](auto& c) { c.keyframes.keyframe_distance_m = -1.0; }, "keyframe_distance_m",
                 "-1");
  expect_invalid([&](auto& c) { c.keyframes.keyframe_angle_deg = nan; }, "keyframe_angle_deg",
                 "nan");
  // The detector's own validation, with its own field names.
  expect_invalid([](auto& c) { c.features.detector.k = 0; }, "k", "0");
  // Loss none ignores the scale.
  OdometryConfig c;
  c.registration.loss = LossKind::none;
  c.registration.loss_scale = 0.0;
  EXPECT_NO_THROW(validate(c));
}

TEST(OdometryConfig, OverridesReplaceOnlyWhatIsGiven) {
  OdometryConfig c = preset("cfear1");
  const std::string before = describe(c);
  apply(PresetOverrides{}, c);
  EXPECT_EQ(describe(c), before);

  PresetOverrides o;
  o.resample_factor = 2.0;
  apply(o, c);
  EXPECT_EQ(c.surface.resample_factor, 2.0);
  EXPECT_EQ(c.surface.grid_resolution_m, 3.5);  // cfear1's r, untouched
  EXPECT_EQ(c.registration.cost, CostKind::p2l);

  EXPECT_EQ(c.surface.keyframe_resample_factor, 0.0);  // keyframes: the scan's own points
  EXPECT_FALSE(keyframes_resampled(c.surface));
  o.keyframe_resample_factor = 3.0;
  apply(o, c);
  EXPECT_TRUE(keyframes_resampled(c.surface));
  EXPECT_EQ(keyframe_surface_settings(c.surface).resample_factor, 3.0);
  EXPECT_NE(describe(c).find(" f=2 keyframe_f=3 "), std::string::npos) << describe(c);
  o.keyframe_resample_factor = 2.0;  // the same grid as the scan's: nothing of their own
  apply(o, c);
  EXPECT_FALSE(keyframes_resampled(c.surface));

  o.grid_resolution_m = 2.0;  // r moves the association distance with it, as in every preset
  o.window_size = 6;
  o.cost = CostKind::p2d;
  apply(o, c);
  EXPECT_EQ(c.surface.grid_resolution_m, 2.0);
  EXPECT_EQ(c.registration.association_distance_m, 2.0);
  EXPECT_EQ(c.keyframes.window_size, 6);
  EXPECT_EQ(c.registration.cost, CostKind::p2d);
  EXPECT_EQ(c.features.detector.k, 12);  // the detector is the preset's
}

TEST(OdometryConfig, InvalidOverridesNameTheFieldAndLeaveTheConfig) {
  const auto expect_refused = [](const PresetOverrides& o, const std::string& field,
                                 const std::string& value) {
    OdometryConfig c = preset("cfear3");
    const std::string before = describe(c);
    expect_config_error([&] { apply(o, c); }, field, value);
    EXPECT_EQ(describe(c), before);
  };
  PresetOverrides f;
  f.resample_factor = 0.5;
  expect_refused(f, "resample_factor", "0.5");
  f.resample_factor = std::numeric_limits<double>::quiet_NaN();
  expect_refused(f, "resample_factor", "nan");
  PresetOverrides k;
  k.keyframe_resample_factor = 0.5;
  expect_refused(k, "keyframe_resample_factor", "0.5");
  k.keyframe_resample_factor = 17.0;
  expect_refused(k, "keyframe_resample_factor", "17");
  k.keyframe_resample_factor = std::numeric_limits<double>::quiet_NaN();
  expect_refused(k, "keyframe_resample_factor", "nan");
  k.resample_factor = 3.0;  // a keyframe grid coarser than the scan's
  k.keyframe_resample_factor = 2.0;
  expect_refused(k, "keyframe_resample_factor", "2");
  PresetOverrides fine;  // r / 16 = 0.03 m: too fine a keyframe grid, named as such
  fine.grid_resolution_m = 0.5;
  fine.keyframe_resample_factor = 16.0;
  expect_refused(fine, "keyframe_resample_factor", "16");
  PresetOverrides r;
  r.grid_resolution_m = -3.0;
  expect_refused(r, "grid_resolution_m", "-3");
  PresetOverrides s;
  s.window_size = 0;
  expect_refused(s, "window_size", "0");
  // A valid field given with an invalid one changes nothing either.
  s.resample_factor = 2.0;
  expect_refused(s, "window_size", "0");
}

TEST(OdometryConfig, DetectorGateIsIntersectedWithTheOdometryRange) {
  OdometryConfig c;
  c.features.detector.min_range_m = 1.0;
  c.features.detector.max_range_m = 100.0;
  const DetectorConfig d = detector_config(c.features);
  EXPECT_EQ(d.min_range_m, 2.5);
  EXPECT_EQ(d.max_range_m, 100.0);
}

TEST(OdometryConfig, ParsersRoundTripAndRejectUnknownNames) {
  for (const auto kind : {CostKind::p2l, CostKind::p2d, CostKind::p2p}) {
    EXPECT_EQ(parse_cost(to_string(kind)), kind);
  }
  for (const auto kind : {LossKind::none, LossKind::huber, LossKind::cauchy}) {
    EXPECT_EQ(parse_loss(to_string(kind)), kind);
  }
  for (const auto kind : {ResidualWeighting::uniform, ResidualWeighting::count,
                          ResidualWeighting::direction, ResidualWeighting::planarity,
                          ResidualWeighting::combined}) {
    EXPECT_EQ(parse_weighting(to_string(kind)), kind);
  }
  try {
    parse_cost("icp", "--cost");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "--cost");
    EXPECT_EQ(e.value(), "icp");
    EXPECT_NE(std::string(e.what()).find("p2l, p2d, p2p"), std::string::npos);
  }
  EXPECT_THROW(parse_loss("tukey"), ConfigError);
  EXPECT_THROW(parse_weighting("fancy"), ConfigError);
}

}  // namespace
}  // namespace bfar::odometry
