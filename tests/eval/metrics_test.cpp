// KITTI drift, ATE and RPE against hand-computed trajectories: a straight
// line with a known scale error, a constant heading error, positions rotated
// about the start, a vehicle turning on the spot, circles, known per-frame
// errors, and pooled vs mean-of-sequences averages.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "bfar/eval/ate.hpp"
#include "bfar/eval/kitti_drift.hpp"
#include "bfar/eval/rpe.hpp"
#include "bfar/core/error.hpp"
#include "eval_test_support.hpp"
#include "../test_units.hpp"

namespace bfar::eval {
namespace {

using test::kPi;

using bfar::test::kDegPerRad;

TEST(KittiDrift, StraightLineWithScaleError) {
  // 1 m per frame, 1001 frames: d_i = i. For a start f and a length L the
  // devkit's last frame is the first with d_l > d_f + L, i.e. l = f + L + 1;
  // the estimate (1.02 x) then ends 0.02 (L + 1) m too far, and the devkit
  // divides by the nominal L: t_err = 2 (L + 1) / L %.
  const auto gt = test::straight_line(1001);
  const auto est = test::straight_line(1001, 1.0, 1.02);
  const SequenceDrift d = kitti_drift(est, gt);
  ASSERT_EQ(d.per_length.size(), 8u);
  double weighted = 0.0;
  std::size_t pairs = 0;
  for (const LengthDrift& l : d.per_length) {
    const auto L = static_cast<std::size_t>(l.length_m);
    // Starts f = 0, 10, ... with f + L + 1 <= 1000.
    const std::size_t starts = (999 - L) / 10 + 1;
    EXPECT_EQ(l.stats.segments, starts) << L;
    ASSERT_TRUE(l.stats.trans_err_pct) << L;
    EXPECT_NEAR(*l.stats.trans_err_pct, 2.0 * (l.length_m + 1) / l.length_m, 1e-9) << L;
    EXPECT_EQ(*l.stats.rot_err_deg_per_100m, 0.0);
    weighted += static_cast<double>(starts) * 2.0 * (l.length_m + 1) / l.length_m;
    pairs += starts;
  }
  EXPECT_NEAR(*d.per_length[0].stats.trans_err_pct, 2.02, 1e-9);
  EXPECT_EQ(d.overall.segments, pairs);
  EXPECT_NEAR(*d.overall.trans_err_pct, weighted / static_cast<double>(pairs), 1e-9);
  EXPECT_EQ(*d.overall.rot_err_deg_per_100m, 0.0);
  EXPECT_DOUBLE_EQ(d.path_length_m, 1000.0);
  // Each segment: first, last frames as the devkit's lastFrameFromSegmentLength.
  EXPECT_EQ(d.segments.front().first, 0u);
  EXPECT_EQ(d.segments.front().last, 101u);
}

TEST(KittiDrift, StepAndCustomLengths) {
  const auto gt = test::straight_line(101);
  const auto est = test::straight_line(101, 1.0, 0.95);
  const SequenceDrift d = kitti_drift(est, gt, {{10, 20, 40}, 4});
  // L = 10: f = 0, 4, ..., f + 11 <= 100 -> f <= 89: 23 starts; L = 20: f <= 79: 20;
  // L = 40: f <= 59: 15.
  EXPECT_EQ(d.per_length[0].stats.segments, 23u);
  EXPECT_EQ(d.per_length[1].stats.segments, 20u);
  EXPECT_EQ(d.per_length[2].stats.segments, 15u);
  EXPECT_NEAR(*d.per_length[2].stats.trans_err_pct, 5.0 * 41.0 / 40.0, 1e-9);
  EXPECT_EQ(d.overall.segments, 58u);
}

TEST(KittiDrift, ConstantHeadingError) {
  // Right positions, every heading off by delta: each relative motion of
  // length D is seen rotated by -delta, so |t(E)| = 2 sin(delta/2) D with no
  // rotation error; D = L + 1 here.
  const double delta = 0.05;
  const auto gt = test::straight_line(301);
  auto est = gt;
  for (auto& p : est) p.yaw = delta;
  const SequenceDrift d = kitti_drift(est, gt, {{100}, 10});
  ASSERT_TRUE(d.overall.trans_err_pct);
  EXPECT_NEAR(*d.overall.trans_err_pct, 100.0 * 2.0 * std::sin(delta / 2) * 101.0 / 100.0, 1e-9);
  EXPECT_NEAR(*d.overall.rot_err_deg_per_100m, 0.0, 1e-12);
}

TEST(KittiDrift, YawRateErrorGivesRotationDrift) {
  // A straight gt; the estimate turns 0.001 rad per frame on the spot as it
  // goes: over l - f = 101 frames the heading error is 0.101 rad, and
  // r_err = 0.101 / 100 rad/m.
  const auto gt = test::straight_line(401);
  auto est = gt;
  for (std::size_t i = 0; i < est.size(); ++i) {
    est[i].yaw = 0.001 * static_cast<double>(i);
  }
  const SequenceDrift d = kitti_drift(est, gt, {{100}, 10});
  EXPECT_NEAR(*d.overall.rot_err_deg_per_100m, 0.101 / 100.0 * kDegPerRad * 100.0, 1e-9);
}

TEST(KittiDrift, InvariantToTheWorldFrames) {
  const auto gt = test::circle(400, 30.0, 200);
  const auto est = test::transformed({12.0, -7.0, 2.0}, gt);
  const auto gt_moved = test::transformed({-3.0, 5.0, -1.0}, gt);
  const SequenceDrift d = kitti_drift(est, gt_moved, {{20, 40, 80}, 5});
  ASSERT_GT(d.overall.segments, 0u);
  EXPECT_NEAR(*d.overall.trans_err_pct, 0.0, 1e-9);
  EXPECT_NEAR(*d.overall.rot_err_deg_per_100m, 0.0, 1e-9);
}

TEST(KittiDrift, CircleWithScaleError) {
  // Radius 50 m, 360 frames per turn: frames are c = 100 sin(pi/360) m apart
  // along the path, so for L = 50 every segment spans k = floor(50/c) + 1 =
  // 58 frames, a chord of 100 sin(58 pi / 360) m. An estimate on a circle of
  // radius 51 m (scale 1.02, same turn per frame) misses by 2 % of the chord,
  // with no rotation error.
  const auto gt = test::circle(720, 50.0, 360);
  const auto est = test::circle(720, 51.0, 360);
  const double c = 100.0 * std::sin(kPi / 360.0);
  ASSERT_EQ(static_cast<int>(std::floor(50.0 / c)) + 1, 58);
  const double chord = 100.0 * std::sin(58.0 * kPi / 360.0);
  const SequenceDrift d = kitti_drift(est, gt, {{50}, 10});
  // Starts f <= 719 - 58.
  EXPECT_EQ(d.overall.segments, (719u - 58u) / 10u + 1u);
  for (const SegmentError& s : d.segments) EXPECT_EQ(s.last - s.first, 58u);
  EXPECT_NEAR(*d.overall.trans_err_pct, 100.0 * 0.02 * chord / 50.0, 1e-9);
  EXPECT_NEAR(*d.overall.rot_err_deg_per_100m, 0.0, 1e-9);
}

TEST(KittiDrift, ShorterThanTheShortestLengthHasNoValue) {
  const auto gt = test::straight_line(50);
  const SequenceDrift d = kitti_drift(gt, gt);  // 49 m < 100 m
  EXPECT_EQ(d.overall.segments, 0u);
  EXPECT_FALSE(d.overall.trans_err_pct.has_value());
  EXPECT_FALSE(d.overall.rot_err_deg_per_100m.has_value());
  for (const LengthDrift& l : d.per_length) EXPECT_FALSE(l.stats.trans_err_pct.has_value());
  // Exactly L metres is still too short: the devkit needs d_l > d_f + L.
  const auto exact = test::straight_line(101);
  EXPECT_EQ(kitti_drift(exact, exact, {{100}, 1}).overall.segments, 0u);
  EXPECT_EQ(kitti_drift(test::straight_line(102), test::straight_line(102), {{100}, 1})
                .overall.segments,
            1u);
}

TEST(KittiDrift, PooledAndMeanOfSequences) {
  // A: 300 m at scale 1.01, L = 100: starts 0..190 -> 20 pairs of 1.01 %.
  // B: 600 m at scale 1.03: starts 0..490 -> 50 pairs of 3.03 %.
  // C: 50 m: no pair, no value.
  const DriftConfig config{{100}, 10};
  const std::vector<SequenceDrift> seqs = {
      kitti_drift(test::straight_line(301, 1.0, 1.01), test::straight_line(301), config),
      kitti_drift(test::straight_line(601, 1.0, 1.03), test::straight_line(601), config),
      kitti_drift(test::straight_line(51), test::straight_line(51), config)};
  ASSERT_EQ(seqs[0].overall.segments, 20u);
  ASSERT_EQ(seqs[1].overall.segments, 50u);
  const CombinedDrift c = combine_drift(seqs);
  EXPECT_EQ(c.sequences, 3u);
  EXPECT_EQ(c.sequences_with_value, 2u);
  EXPECT_EQ(c.pooled.segments, 70u);
  EXPECT_NEAR(*c.pooled.trans_err_pct, (20 * 1.01 + 50 * 3.03) / 70.0, 1e-9);  // 2.452857...
  EXPECT_NEAR(*c.mean_of_sequences.trans_err_pct, (1.01 + 3.03) / 2.0, 1e-9);  // 2.02
  EXPECT_EQ(c.mean_of_sequences.segments, 70u);
  ASSERT_EQ(c.per_length.size(), 1u);
  EXPECT_NEAR(*c.per_length[0].stats.trans_err_pct, *c.pooled.trans_err_pct, 1e-12);

  const std::vector<SequenceDrift> none = {seqs[2]};
  const CombinedDrift n = combine_drift(none);
  EXPECT_FALSE(n.pooled.trans_err_pct.has_value());
  EXPECT_FALSE(n.mean_of_sequences.trans_err_pct.has_value());

  const std::vector<SequenceDrift> mixed = {
      seqs[0], kitti_drift(test::straight_line(301), test::straight_line(301), {{50}, 10})};
  EXPECT_THROW(combine_drift(mixed), InputError);
}

TEST(KittiDrift, BadConfigAndInput) {
  const auto gt = test::straight_line(10);
  try {
    kitti_drift(gt, gt, {{100}, 0});
    FAIL() << "no error for step 0";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "step");
    EXPECT_EQ(e.value(), "0");
  }
  EXPECT_THROW(kitti_drift(gt, gt, {{}, 10}), ConfigError);
  EXPECT_THROW(kitti_drift(gt, gt, {{100, 50}, 10}), ConfigError);
  EXPECT_THROW(kitti_drift(gt, gt, {{-1}, 10}), ConfigError);
  EXPECT_THROW(kitti_drift(gt, gt, {{std::nan("")}, 10}), ConfigError);
  EXPECT_THROW(kitti_drift(test::straight_line(9), gt), InputError);
  auto bad = gt;
  bad[3].x = std::nan("");
  try {
    kitti_drift(bad, gt);
    FAIL() << "no error for NaN";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimate pose 3 is not finite"), std::string::npos)
        << e.what();
  }
}

TEST(Ate, PositionsRotatedAboutTheStart) {
  // An L-shaped path; the estimate's positions rotated by phi about the
  // start, its headings unchanged. Aligned: 0 (a rigid motion). Unaligned,
  // both start at the same pose, so each position is off by the chord
  // 2 sin(phi/2) |p_i|.
  std::vector<io::Pose2> gt;
  for (int i = 0; i <= 20; ++i) gt.push_back({static_cast<double>(i), 0, 0});
  for (int j = 1; j <= 10; ++j) gt.push_back({20, static_cast<double>(j), kPi / 2});
  const double phi = 0.1;
  std::vector<io::Pose2> est;
  double sum2 = 0.0;
  for (const io::Pose2& p : gt) {
    est.push_back({std::cos(phi) * p.x - std::sin(phi) * p.y,
                   std::sin(phi) * p.x + std::cos(phi) * p.y, p.yaw});
    const double e = 2.0 * std::sin(phi / 2) * std::hypot(p.x, p.y);
    sum2 += e * e;
  }
  const AteResult aligned = ate_aligned(est, gt);
  EXPECT_NEAR(aligned.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(aligned.alignment.yaw, -phi, 1e-12);
  EXPECT_NEAR(aligned.alignment.x, 0.0, 1e-9);
  EXPECT_NEAR(aligned.alignment.y, 0.0, 1e-9);
  const AteResult unaligned = ate_unaligned(est, gt);
  EXPECT_EQ(unaligned.frames, gt.size());
  EXPECT_NEAR(unaligned.rmse_m, std::sqrt(sum2 / static_cast<double>(gt.size())), 1e-9);
  EXPECT_NEAR(unaligned.max_m, 2.0 * std::sin(phi / 2) * std::hypot(20.0, 10.0), 1e-9);
}

TEST(Ate, ConstantHeadingErrorUnaligned) {
  // Right positions, heading off by delta from the start: seen from the
  // first pose the estimate's frame i lies at R(-delta) p_i, an error of
  // 2 sin(delta/2) i metres; aligned, the positions match exactly.
  const double delta = 0.2;
  const auto gt = test::straight_line(11);
  auto est = gt;
  for (auto& p : est) p.yaw = delta;
  double sum2 = 0.0;
  for (int i = 0; i <= 10; ++i) sum2 += std::pow(2.0 * std::sin(delta / 2) * i, 2);
  EXPECT_NEAR(ate_unaligned(est, gt).rmse_m, std::sqrt(sum2 / 11.0), 1e-12);
  EXPECT_NEAR(ate_aligned(est, gt).rmse_m, 0.0, 1e-12);
}

TEST(Ate, AlignmentRecoversAWorldChange) {
  const auto gt = test::circle(100, 20.0, 100);
  const io::Pose2 world{100.0, -50.0, 0.7};
  const auto est = test::transformed(world.inverse(), gt);
  const AteResult a = ate_aligned(est, gt);
  EXPECT_NEAR(a.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(a.alignment.x, world.x, 1e-9);
  EXPECT_NEAR(a.alignment.y, world.y, 1e-9);
  EXPECT_NEAR(a.alignment.yaw, world.yaw, 1e-12);
  EXPECT_NEAR(ate_unaligned(est, gt).rmse_m, 0.0, 1e-9);
}

TEST(Ate, OneDisplacedFrameAndBadInput) {
  // Frame 4 of 5 is 0.4 m off, the start is right: unaligned, the errors are
  // 0, 0, 0, 0, 0.4, so RMSE = 0.4 / sqrt(5) and mean = 0.4 / 5.
  const auto gt = test::straight_line(5);
  auto est = gt;
  est[4].y = 0.4;
  EXPECT_NEAR(ate_unaligned(est, gt).rmse_m, 0.4 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(ate_unaligned(est, gt).mean_m, 0.4 / 5.0, 1e-12);
  EXPECT_NEAR(ate_unaligned(est, gt).max_m, 0.4, 1e-12);
  EXPECT_LT(ate_aligned(est, gt).rmse_m, 0.4 / std::sqrt(5.0));  // the fit spreads it out
  // One pose: aligned onto it exactly.
  EXPECT_NEAR(ate_aligned(std::vector<io::Pose2>{{3, 4, 1}}, std::vector<io::Pose2>{{0, 0, 0}})
                  .rmse_m,
              0.0, 1e-12);
  EXPECT_THROW(ate_aligned(std::vector<io::Pose2>{}, std::vector<io::Pose2>{}), InputError);
  EXPECT_THROW(ate_aligned(test::straight_line(4), gt), InputError);
  est[2].yaw = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ate_unaligned(est, gt), InputError);
}

TEST(Rpe, KnownPerFrameErrors) {
  // Every relative motion of the estimate is the truth followed by an error
  // D_i: E_i = (M_i D_i)^-1 M_i = D_i^-1, so |t(E_i)| = |t(D_i)| and
  // |yaw(E_i)| = |yaw(D_i)|. Alternate D = (0.1, 0, 0.01) and (0, -0.3, -0.03).
  const auto gt = test::circle(41, 10.0, 40);
  std::vector<io::Pose2> motions;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const io::Pose2 d = i % 2 ? io::Pose2{0.1, 0, 0.01} : io::Pose2{0, -0.3, -0.03};
    motions.push_back(io::between(gt[i - 1], gt[i]) * d);
  }
  const auto est = compose_motions(motions, gt.front());
  const auto r = rpe(est, gt);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->pairs, 40u);
  EXPECT_NEAR(r->trans_mean_m, 0.2, 1e-9);
  EXPECT_NEAR(r->trans_rmse_m, std::sqrt((0.01 + 0.09) / 2.0), 1e-9);
  EXPECT_NEAR(r->rot_mean_deg, 0.02 * kDegPerRad, 1e-9);
  EXPECT_NEAR(r->rot_rmse_deg, std::sqrt((1e-4 + 9e-4) / 2.0) * kDegPerRad, 1e-9);
  EXPECT_NEAR(r->trans_m[0], 0.1, 1e-9);
  EXPECT_NEAR(r->trans_m[1], 0.3, 1e-9);
}

TEST(Rpe, TurningOnTheSpot) {
  // A pure rotation: the vehicle stays at the origin and turns 2 degrees per
  // frame; the estimate turns 2.2. RPE: 0.2 degrees per frame, no
  // translation; no distance travelled, so no drift value; ATE 0 both ways.
  std::vector<io::Pose2> gt, est;
  for (int i = 0; i < 30; ++i) {
    gt.push_back({0, 0, io::wrap_angle(2.0 * i / kDegPerRad)});
    est.push_back({0, 0, io::wrap_angle(2.2 * i / kDegPerRad)});
  }
  const auto r = rpe(est, gt);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->rot_mean_deg, 0.2, 1e-9);
  EXPECT_NEAR(r->rot_rmse_deg, 0.2, 1e-9);
  EXPECT_NEAR(r->trans_rmse_m, 0.0, 1e-12);
  EXPECT_FALSE(kitti_drift(est, gt).overall.trans_err_pct.has_value());
  EXPECT_NEAR(ate_aligned(est, gt).rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(ate_unaligned(est, gt).rmse_m, 0.0, 1e-12);
}

TEST(Rpe, DeltaAndTooFewFrames) {
  const auto gt = test::straight_line(11);
  const auto est = test::straight_line(11, 1.0, 1.1);
  const auto r3 = rpe(est, gt, 3);  // 3 m apart, 0.3 m too long
  ASSERT_TRUE(r3.has_value());
  EXPECT_EQ(r3->pairs, 8u);
  EXPECT_NEAR(r3->trans_mean_m, 0.3, 1e-9);
  EXPECT_FALSE(rpe(test::straight_line(1), test::straight_line(1)).has_value());
  EXPECT_FALSE(rpe(est, gt, 11).has_value());
  EXPECT_THROW(rpe(est, gt, 0), ConfigError);
  EXPECT_THROW(rpe(est, test::straight_line(10)), InputError);
}

}  // namespace
}  // namespace bfar::eval
