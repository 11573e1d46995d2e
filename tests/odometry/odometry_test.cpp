// The whole pipeline on rendered synthetic sequences: drift within bounds,
// identical results with detection run ahead on threads, degenerate scans
// flagged with finite poses and recovery afterwards, bad stamps.
//
// The sequence: a town street (synthetic_radar.hpp), 400 x 1500 bins at
// 0.0438 m (66 m), 4 Hz with per-azimuth stamps and motion skew, the
// vehicle already at 8 m/s on the first scan (so the first registration
// starts from a 2 m wrong prediction), then a left and a right turn of
// 0.15 rad/s: 40 scans, 78 m. Stamps are mid-sweep.
#include <cstdio>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "bfar/core/error.hpp"
#include "bfar/odometry/odometry.hpp"
#include "synthetic_radar.hpp"
#include "../test_units.hpp"

namespace bfar::odometry {
namespace {

using bfar::test::kDegPerRad;

struct Sequence {
  std::vector<ScanU8> scans;
  std::vector<std::int64_t> stamps;
  std::vector<io::Pose2> truth;  // T_{world<-i}, world = the first scan's frame
  double path_m = 0.0;
};

Sequence render_sequence(std::size_t count, const test::RadarModel& model, std::uint32_t seed) {
  const test::World world = test::make_street(200.0, seed);
  const test::Trajectory trajectory{{{2.5, 8.0, 0.0}, {2.0, 8.0, 0.15}, {2.0, 8.0, -0.15},
                                     {30.0, 8.0, 0.0}}};
  std::mt19937 rng(seed);
  Sequence s;
  const io::Pose2 origin = trajectory.pose(0.5 * model.period_s).inverse();
  for (std::size_t i = 0; i < count; ++i) {
    const double t0 = model.period_s * static_cast<double>(i);
    const double stamp = t0 + 0.5 * model.period_s;
    s.scans.push_back(test::render(world, trajectory, t0, model, rng));
    s.stamps.push_back(static_cast<std::int64_t>(std::llround(stamp * 1e6)));
    s.truth.push_back(origin * trajectory.pose(stamp));
    if (i > 0) s.path_m += io::between(s.truth[i - 1], s.truth[i]).translation_norm();
  }
  return s;
}

class SyntheticSequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    test::RadarModel model;
    model.bins = 1500;
    sequence_ = new Sequence(render_sequence(40, model, 1));
  }
  static void TearDownTestSuite() {
    delete sequence_;
    sequence_ = nullptr;
  }
  static const Sequence& seq() { return *sequence_; }

  struct Drift {
    double final_translation_percent = 0.0;
    double final_yaw_deg = 0.0;
    double mean_rpe_m = 0.0;
    double mean_rpe_deg = 0.0;
    std::size_t degenerate = 0;
    std::size_t keyframes = 0;
  };

  static Drift run(const OdometryConfig& config, std::vector<OdometryStep>* steps = nullptr) {
    Odometry odometry(config);
    Drift d;
    io::Pose2 last;
    for (std::size_t i = 0; i < seq().scans.size(); ++i) {
      const OdometryStep step = odometry.process(seq().scans[i].view(), seq().stamps[i]);
      EXPECT_TRUE(std::isfinite(step.pose.x) && std::isfinite(step.pose.y) &&
                  std::isfinite(step.pose.yaw));
      if (i > 0) {
        const io::Pose2 error =
            io::between(io::between(seq().truth[i - 1], seq().truth[i]), step.relative);
        d.mean_rpe_m += error.translation_norm();
        d.mean_rpe_deg += std::abs(error.yaw) * kDegPerRad;
      }
      d.degenerate += step.degenerate ? 1 : 0;
      d.keyframes += step.keyframe ? 1 : 0;
      last = step.pose;
      if (steps != nullptr) steps->push_back(step);
    }
    const std::size_t n = seq().scans.size() - 1;
    d.mean_rpe_m /= static_cast<double>(n);
    d.mean_rpe_deg /= static_cast<double>(n);
    const io::Pose2 error = io::between(seq().truth.back(), last);
    d.final_translation_percent = 100.0 * error.translation_norm() / seq().path_m;
    d.final_yaw_deg = error.yaw * kDegPerRad;
    return d;
  }

  static Sequence* sequence_;
};

Sequence* SyntheticSequence::sequence_ = nullptr;

// Bounds. Published CFEAR-3 drift on real Oxford data is 1.31 % / 0.40 deg
// per 100 m; this street is poorer in structure along the direction of
// travel (long façades, few corners per scan) and has a 66 m range, and
// here the error is the end-point error of a single 78 m run, not an
// average over 100-800 m segments. The pipeline measured 0.06-1.6 % and
// 0.1-1.1 deg over eight rendered worlds with cfear3 (this one, seed 1:
// 0.40 %, 0.44 deg, 7 cm and 0.11 deg mean per-step error). With the sweep-
// middle reference and the start-up de-skew (odometry.hpp), which the real
// Oxford clip needs (its second pair: 0.93 m -> 0.09 m), this world measures
// 0.97 %, 0.59 deg, 9.4 cm and 0.11 deg: the bounds below sit about 1.5x
// above that, so a regression fails them; the failure modes seen while
// building it (no along-track structure, P2P left at a 2 m wrong first
// prediction, a world the vehicle drove out of) gave 8-35 %.
TEST_F(SyntheticSequence, Cfear3StaysWithinDriftBounds) {
  std::vector<OdometryStep> steps;
  const Drift d = run(preset("cfear3"), &steps);
  std::printf("cfear3: %.3f %%, %.3f deg, mean step error %.4f m %.4f deg\n",
              d.final_translation_percent, d.final_yaw_deg, d.mean_rpe_m, d.mean_rpe_deg);
  EXPECT_LT(d.final_translation_percent, 1.5);
  EXPECT_LT(std::abs(d.final_yaw_deg), 0.9);
  EXPECT_LT(d.mean_rpe_m, 0.13);  // per 2 m step
  EXPECT_LT(d.mean_rpe_deg, 0.16);
  EXPECT_EQ(d.degenerate, 0u);
  EXPECT_GE(d.keyframes, 30u);  // 2 m per scan > 1.5 m: nearly every scan
  // The first scan is the world; the others register and report it.
  EXPECT_EQ(steps[0].registration.status, RegistrationStatus::no_keyframes);
  EXPECT_TRUE(steps[0].keyframe);
  EXPECT_EQ(steps[0].pose.x, 0.0);
  for (std::size_t i = 1; i < steps.size(); ++i) {
    const OdometryStep& s = steps[i];
    EXPECT_TRUE(s.registration.converged) << i;
    EXPECT_GT(s.registration.correspondences, 50u) << i;
    EXPECT_GT(s.registration.inliers, 0u) << i;
    EXPECT_GT(s.registration.iterations, 0) << i;
    EXPECT_GT(s.points, 500u) << i;
    EXPECT_GT(s.surface_points, 50u) << i;
    // The total holds every stage (a stage left out of it would fail this).
    const double stages = s.timings.detect_ms + s.timings.points_ms + s.timings.motion_comp_ms +
                          s.timings.surface_ms + s.timings.registration_ms;
    EXPECT_GE(s.timings.total_ms, stages * (1.0 - 1e-9)) << i;
    EXPECT_GT(s.timings.detect_ms, 0.0);
  }
  // The velocity estimate follows the 8 m/s drive and the turns.
  EXPECT_NEAR(steps[8].velocity.vx, 8.0, 1.0);
  EXPECT_NEAR(steps[13].velocity.omega, 0.15, 0.05);
  EXPECT_NEAR(steps[21].velocity.omega, -0.15, 0.05);
}

TEST_F(SyntheticSequence, EveryCostAndLossTracks) {
  const Drift p2l = run(preset("cfear1"));
  EXPECT_LT(p2l.final_translation_percent, 3.5);
  EXPECT_EQ(p2l.degenerate, 0u);
  OdometryConfig p2d = preset("cfear3");
  p2d.registration.cost = CostKind::p2d;
  const Drift dist = run(p2d);
  EXPECT_LT(dist.final_translation_percent, 3.5);
  EXPECT_EQ(dist.degenerate, 0u);
  OdometryConfig cauchy = preset("cfear2");
  cauchy.registration.loss = LossKind::cauchy;
  const Drift c = run(cauchy);
  EXPECT_LT(c.final_translation_percent, 3.5);
  EXPECT_EQ(c.degenerate, 0u);
}

// Keyframes on a denser grid of their own (keyframe_resample_factor): each
// keyframe holds more points than its scan registered with, the estimate
// changes and still tracks; the factor equal to f is the preset, bit for bit.
TEST_F(SyntheticSequence, KeyframesOnTheirOwnGridTrack) {
  std::vector<OdometryStep> plain, same;
  const Drift base = run(preset("cfear3"), &plain);
  OdometryConfig equal = preset("cfear3");
  equal.surface.keyframe_resample_factor = equal.surface.resample_factor;
  run(equal, &same);
  ASSERT_EQ(same.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(same[i].pose.x, plain[i].pose.x) << i;
    EXPECT_EQ(same[i].pose.y, plain[i].pose.y) << i;
    EXPECT_EQ(same[i].pose.yaw, plain[i].pose.yaw) << i;
  }

  OdometryConfig dense = preset("cfear3");
  dense.surface.keyframe_resample_factor = 3.0;
  std::vector<OdometryStep> steps;
  const Drift d = run(dense, &steps);
  std::printf("cfear3, keyframes at r/3: %.3f %%, %.3f deg, mean step error %.4f m %.4f deg "
              "(r: %.3f %%, %.4f m)\n",
              d.final_translation_percent, d.final_yaw_deg, d.mean_rpe_m, d.mean_rpe_deg,
              base.final_translation_percent, base.mean_rpe_m);
  // Measured 0.022 % end-point drift, 0.050 m and 0.067 deg per step (the
  // preset: 0.97 %, 0.094 m, 0.106 deg). The per-step bounds sit 1.5x above
  // and under the preset's own figures; the end-point drift, one lucky
  // number of a single run, is held at half the preset's.
  EXPECT_LT(d.final_translation_percent, 0.5);
  EXPECT_LT(d.mean_rpe_m, 0.075);
  EXPECT_LT(d.mean_rpe_m, 0.8 * base.mean_rpe_m);
  EXPECT_LT(d.mean_rpe_deg, 0.1);
  EXPECT_EQ(d.degenerate, 0u);
  EXPECT_NE(steps.back().pose.x, plain.back().pose.x);
  // The window's latest keyframe is the last scan that became one, on its own grid.
  Odometry odometry(dense);
  std::size_t scan_points = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    const OdometryStep step = odometry.process(seq().scans[i].view(), seq().stamps[i]);
    if (step.keyframe) scan_points = step.surface_points;
  }
  ASSERT_GT(scan_points, 0u);
  EXPECT_GT(odometry.keyframes().latest().points.size(), 2 * scan_points);
}

TEST_F(SyntheticSequence, DetectionAheadOnThreadsGivesIdenticalResults) {
  const OdometryConfig config = preset("cfear3");
  const std::size_t n = 12;
  // Reference: the convenience path, detection inline.
  Odometry inline_odometry(config);
  std::vector<OdometryStep> reference;
  for (std::size_t i = 0; i < n; ++i) {
    reference.push_back(inline_odometry.process(seq().scans[i].view(), seq().stamps[i]));
  }
  for (const int threads : {2, 3}) {
    // Each worker has its own FeatureExtractor and takes every threads-th scan.
    std::vector<FrameFeatures> features(n);
    std::vector<std::thread> workers;
    for (int w = 0; w < threads; ++w) {
      workers.emplace_back([&, w] {
        FeatureExtractor extractor(config.features);
        for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(threads)) {
          extractor.extract(seq().scans[i].view(), seq().stamps[i], features[i]);
        }
      });
    }
    for (auto& worker : workers) worker.join();
    Odometry odometry(config);
    for (std::size_t i = 0; i < n; ++i) {
      const OdometryStep step = odometry.process(features[i]);
      EXPECT_EQ(step.pose.x, reference[i].pose.x) << i;
      EXPECT_EQ(step.pose.y, reference[i].pose.y) << i;
      EXPECT_EQ(step.pose.yaw, reference[i].pose.yaw) << i;
      EXPECT_EQ(step.registration.iterations, reference[i].registration.iterations) << i;
      EXPECT_EQ(step.surface_points, reference[i].surface_points) << i;
    }
  }
}

TEST_F(SyntheticSequence, DegenerateScansAreFlaggedAndTheSequenceRecovers) {
  const OdometryConfig config = preset("cfear3");
  Odometry odometry(config);
  // Scans 6-8 replaced by: an all-zero scan (no detections), an empty view,
  // and a noise-only scan (a world with nothing in it: only speckle).
  const ScanU8 zero = ScanU8::zeros(400, 1500);
  test::RadarModel model;
  model.bins = 1500;
  std::mt19937 rng(99);
  const ScanU8 noise = test::render(test::World{}, test::Trajectory{{{1.0, 0.0, 0.0}}}, 2.0, model, rng);  // scan 8's time
  const ScanViewU8 empty{};
  std::vector<OdometryStep> steps;
  for (std::size_t i = 0; i < 16; ++i) {
    const ScanViewU8 view = i == 6 ? zero.view() : i == 7 ? empty : i == 8 ? noise.view()
                                                                   : seq().scans[i].view();
    steps.push_back(odometry.process(view, seq().stamps[i]));
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const OdometryStep& s = steps[i];
    EXPECT_TRUE(std::isfinite(s.pose.x) && std::isfinite(s.pose.y) && std::isfinite(s.pose.yaw));
    EXPECT_TRUE(std::isfinite(s.velocity.vx) && std::isfinite(s.velocity.omega));
    const bool bad = i >= 6 && i <= 8;
    EXPECT_EQ(s.degenerate, bad) << i;
    if (bad) {
      EXPECT_FALSE(s.keyframe);
      // Nothing to use (6, 7), or speckle that matches nothing (8).
      EXPECT_TRUE(s.registration.status == RegistrationStatus::too_few_surface_points ||
                  s.registration.status == RegistrationStatus::too_few_correspondences)
          << i << ": " << to_string(s.registration.status);
      // Constant-velocity prediction from the previous pose, velocity kept.
      // (over the time between the reference instants: the sweep middles of
      // timed scans, the stamp of the untimed empty view 7).
      const double dt = static_cast<double>(s.reference_us - steps[i - 1].reference_us) * 1e-6;
      const io::Pose2 predicted = steps[i - 1].pose * exp_twist(steps[5].velocity, dt);
      EXPECT_NEAR(s.pose.x, predicted.x, 1e-9);
      EXPECT_NEAR(s.pose.y, predicted.y, 1e-9);
      EXPECT_EQ(s.velocity.vx, steps[5].velocity.vx);
    } else if (i > 0) {
      EXPECT_TRUE(s.registration.converged) << i;
    }
  }
  EXPECT_EQ(steps[6].points, 0u);
  EXPECT_EQ(steps[7].points, 0u);
  EXPECT_EQ(steps[6].registration.status, RegistrationStatus::too_few_surface_points);
  EXPECT_GT(steps[8].points, 0u);  // speckle above z_min, but no structure
  // Recovered: the pose is back on the truth after the gap.
  for (const std::size_t i : {9u, 12u, 15u}) {
    const io::Pose2 error = io::between(seq().truth[i], steps[i].pose);
    EXPECT_LT(error.translation_norm(), 0.6) << i;
    EXPECT_LT(std::abs(error.yaw) * kDegPerRad, 1.0) << i;
  }
}

TEST_F(SyntheticSequence, ADegenerateFirstScanIsFollowedByAFreshStart) {
  Odometry odometry(preset("cfear1"));
  const ScanU8 zero = ScanU8::zeros(400, 1500);
  const OdometryStep first = odometry.process(zero.view(), seq().stamps[0]);
  EXPECT_TRUE(first.degenerate);
  EXPECT_FALSE(first.keyframe);
  EXPECT_EQ(first.registration.status, RegistrationStatus::no_keyframes);
  EXPECT_TRUE(odometry.keyframes().empty());
  // The next scan becomes the first keyframe at the (zero-velocity) prediction.
  const OdometryStep second = odometry.process(seq().scans[1].view(), seq().stamps[1]);
  EXPECT_FALSE(second.degenerate);
  EXPECT_TRUE(second.keyframe);
  EXPECT_EQ(second.pose.x, 0.0);
  for (std::size_t i = 2; i < 8; ++i) {
    const OdometryStep s = odometry.process(seq().scans[i].view(), seq().stamps[i]);
    EXPECT_TRUE(s.registration.converged) << i;
    const io::Pose2 truth = io::between(seq().truth[1], seq().truth[i]);
    EXPECT_LT(io::between(truth, s.pose).translation_norm(), 0.5) << i;
  }
}

TEST_F(SyntheticSequence, StampsMustIncreaseAndResetStartsOver) {
  Odometry odometry(preset("cfear1"));
  const OdometryStep a = odometry.process(seq().scans[0].view(), seq().stamps[0]);
  const OdometryStep b = odometry.process(seq().scans[1].view(), seq().stamps[1]);
  for (const std::int64_t stamp : {seq().stamps[1], seq().stamps[0]}) {
    try {
      odometry.process(seq().scans[2].view(), stamp);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::to_string(stamp)), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(odometry.scans(), 2u);  // unchanged by the failures
  EXPECT_EQ(odometry.pose().x, b.pose.x);
  odometry.reset();
  EXPECT_EQ(odometry.scans(), 0u);
  EXPECT_TRUE(odometry.keyframes().empty());
  const OdometryStep a2 = odometry.process(seq().scans[0].view(), seq().stamps[0]);
  const OdometryStep b2 = odometry.process(seq().scans[1].view(), seq().stamps[1]);
  EXPECT_EQ(a2.pose.x, a.pose.x);
  EXPECT_EQ(b2.pose.x, b.pose.x);
  EXPECT_EQ(b2.pose.yaw, b.pose.yaw);
  EXPECT_THROW(Odometry{[] {
                 OdometryConfig c;
                 c.keyframes.window_size = 0;
                 return c;
               }()},
               ConfigError);
}

TEST(Odometry, ASeededVelocityDrivesThePrediction) {
  Odometry odometry(preset("cfear3"));
  const ScanU8 zero = ScanU8::zeros(16, 64);
  odometry.process(zero.view(), 1'000'000);
  const Twist2 seed{8.0, 0.0, 0.1};
  odometry.set_velocity(seed);
  const OdometryStep step = odometry.process(zero.view(), 1'250'000);
  EXPECT_TRUE(step.degenerate);
  const io::Pose2 expected = exp_twist(seed, 0.25);
  EXPECT_NEAR(step.pose.x, expected.x, 1e-12);
  EXPECT_NEAR(step.pose.y, expected.y, 1e-12);
  EXPECT_NEAR(step.pose.yaw, 0.025, 1e-12);
  EXPECT_EQ(step.velocity.vx, 8.0);
  EXPECT_THROW(odometry.set_velocity({std::nan(""), 0.0, 0.0}), InputError);
  EXPECT_EQ(odometry.velocity().vx, 8.0);
}

}  // namespace
}  // namespace bfar::odometry
