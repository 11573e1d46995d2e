// Association of estimate and ground truth (by index, by timestamp, with a
// tolerance), the one-call evaluation of files, its combination over
// sequences and its JSON summary.
#include "bfar/eval/evaluation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../io/io_test_support.hpp"
#include "bfar/eval/evaluation_json.hpp"
#include "bfar/core/error.hpp"
#include "eval_test_support.hpp"

namespace bfar::eval {
namespace {

namespace fs = std::filesystem;

std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(Association, ByIndexNeedsTheSameCount) {
  const Trajectory est{{}, test::straight_line(120)};
  const Trajectory gt{{}, test::straight_line(100)};
  const std::string what = message_of([&] { associate(est, gt, "est.txt", "gt.txt"); });
  EXPECT_NE(what.find("estimate est.txt has 120 poses, ground truth gt.txt has 100"),
            std::string::npos)
      << what;
  EXPECT_THROW(associate(gt, est, "a", "b"), InputError);
  const auto ok = associate(gt, gt, "a", "b");
  EXPECT_FALSE(ok.by_timestamp);
  EXPECT_EQ(ok.ground_truth.size(), 100u);
}

TEST(Association, ByTimestampExactOrWithinTheTolerance) {
  // Ground truth every 50 ms from t = 0 (1 m/s); the estimate every 250 ms
  // from 1 s, 3 us late: exact matching fails, 5 us succeeds.
  const Trajectory gt = test::with_stamps(test::straight_line(201, 0.05), 0, 50'000);
  Trajectory est = test::with_stamps(test::straight_line(21, 0.25), 1'000'003, 250'000);
  const std::string what = message_of([&] { associate(est, gt, "e", "g"); });
  EXPECT_NE(what.find("no pose within 0 us of estimate e pose 0 (t = 1000003 us)"),
            std::string::npos)
      << what;
  AssociationConfig config;
  config.max_time_difference_us = 5;
  const auto a = associate(est, gt, "e", "g", config);
  EXPECT_TRUE(a.by_timestamp);
  EXPECT_EQ(a.max_abs_time_difference_us, 3);
  ASSERT_EQ(a.ground_truth.size(), 21u);
  EXPECT_EQ(a.ground_truth.stamps_us[0], 1'000'000);
  EXPECT_EQ(a.ground_truth.stamps_us[20], 6'000'000);
  EXPECT_NEAR(a.ground_truth.poses[20].x, 6.0, 1e-12);
  config.max_time_difference_us = -1;
  EXPECT_THROW(associate(est, gt, "e", "g", config), ConfigError);
  // Too wide: two estimated poses on one ground-truth pose.
  const Trajectory dense = test::with_stamps(test::straight_line(5), 0, 10);
  const Trajectory sparse = test::with_stamps(test::straight_line(2), 0, 1000);
  config.max_time_difference_us = 100;
  EXPECT_NE(message_of([&] { associate(dense, sparse, "e", "g", config); })
                .find("both pair with ground-truth pose 0"),
            std::string::npos);
}

TEST(Association, GroundTruthShorterThanTheEstimateIsAnError) {
  const Trajectory gt = test::with_stamps(test::straight_line(50), 0, 100);
  const Trajectory est = test::with_stamps(test::straight_line(60), 0, 100);
  const std::string what = message_of([&] { associate(est, gt, "est.tum", "gt.tum"); });
  EXPECT_NE(what.find("estimate est.tum pose 50 (t = 5000 us)"), std::string::npos) << what;
  EXPECT_NE(what.find("covers 0 us .. 4900 us"), std::string::npos) << what;
  EXPECT_NE(what.find("shorter than the estimate"), std::string::npos) << what;
  // The other way round is fine: the estimate covers part of the ground truth.
  EXPECT_EQ(associate(gt, est, "a", "b").ground_truth.size(), 50u);
}

TEST(Association, BadTrajectories) {
  const Trajectory empty;
  const Trajectory gt{{}, test::straight_line(3)};
  EXPECT_NE(message_of([&] { associate(empty, gt, "e", "g"); }).find("estimate e has no poses"),
            std::string::npos);
  Trajectory nan = gt;
  nan.poses[1].yaw = std::nan("");
  EXPECT_NE(message_of([&] { associate(nan, gt, "e", "g"); }).find("pose 1 is not finite"),
            std::string::npos);
  Trajectory unsorted = test::with_stamps(test::straight_line(3), 0, 10);
  unsorted.stamps_us[2] = 5;
  EXPECT_THROW(associate(unsorted, unsorted, "e", "g"), InputError);
  Trajectory short_stamps = test::with_stamps(test::straight_line(3), 0, 10);
  short_stamps.stamps_us.pop_back();
  EXPECT_THROW(associate(short_stamps, gt, "e", "g"), InputError);
}

class EvaluateFiles : public io::test::ScratchDirTest {};

TEST_F(EvaluateFiles, KittiFilesEndToEnd) {
  const Trajectory gt{{}, test::straight_line(301)};
  const Trajectory est{{}, test::straight_line(301, 1.0, 1.02)};
  write_trajectory(file("gt.txt"), gt, TrajectoryFormat::kitti);
  write_trajectory(file("est.txt"), est, TrajectoryFormat::kitti);
  EvaluationConfig config;
  config.drift = {{100}, 10};
  const SequenceEvaluation s =
      evaluate_files(file("est.txt"), file("gt.txt"), std::nullopt, config);
  EXPECT_EQ(s.frames, 301u);
  EXPECT_FALSE(s.by_timestamp);
  EXPECT_DOUBLE_EQ(s.length_m, 300.0);
  EXPECT_NEAR(*s.drift.overall.trans_err_pct, 2.02, 1e-9);
  ASSERT_TRUE(s.rpe);
  EXPECT_NEAR(s.rpe->trans_rmse_m, 0.02, 1e-9);
  // Unaligned: frame i is 0.02 i m off; aligned, the best rigid fit of a
  // scaled line centres the error: 0.02 (i - 150).
  double u2 = 0, a2 = 0;
  for (int i = 0; i <= 300; ++i) {
    u2 += std::pow(0.02 * i, 2);
    a2 += std::pow(0.02 * (i - 150), 2);
  }
  EXPECT_NEAR(s.ate_unaligned.rmse_m, std::sqrt(u2 / 301), 1e-9);
  EXPECT_NEAR(s.ate.rmse_m, std::sqrt(a2 / 301), 1e-9);

  const nlohmann::json j = to_json(s);
  EXPECT_NEAR(j["trans_err_pct"].get<double>(), 2.02, 1e-9);
  EXPECT_EQ(j["rot_err_deg_per_100m"].get<double>(), 0.0);
  EXPECT_EQ(j["segments"], 20);
  EXPECT_EQ(j["frames"], 301);
  EXPECT_EQ(j["matched_by"], "index");
  for (const char* key : {"ate_m", "ate_unaligned_m", "rpe_trans_m", "rpe_rot_deg", "length_m"})
    EXPECT_TRUE(j[key].is_number()) << key;
  EXPECT_EQ(j["per_length"].size(), 1u);

  // The ground truth one frame short: an error naming both files and counts.
  write_trajectory(file("gt.txt"), Trajectory{{}, test::straight_line(300)},
                   TrajectoryFormat::kitti);
  const std::string what =
      message_of([&] { evaluate_files(file("est.txt"), file("gt.txt"), std::nullopt, config); });
  EXPECT_NE(what.find("est.txt has 301 poses"), std::string::npos) << what;
  EXPECT_NE(what.find("gt.txt has 300"), std::string::npos) << what;
}

TEST_F(EvaluateFiles, TimestampedFilesInMixedFormats) {
  const Trajectory gt = test::with_stamps(test::circle(400, 40.0, 200), 5'000'000, 250'000);
  Trajectory est = gt;
  est.poses = test::transformed({3.0, 4.0, 0.5}, gt.poses);  // another world frame
  est.poses.resize(300);
  est.stamps_us.resize(300);
  write_trajectory(file("gt.boreas"), gt, TrajectoryFormat::boreas);
  write_trajectory(file("est.tum"), est, TrajectoryFormat::tum);
  EvaluationConfig config;
  config.drift = {{20, 40}, 4};
  const SequenceEvaluation s =
      evaluate_files(file("est.tum"), file("gt.boreas"), std::nullopt, config);
  EXPECT_TRUE(s.by_timestamp);
  EXPECT_EQ(s.frames, 300u);
  EXPECT_NEAR(*s.drift.overall.trans_err_pct, 0.0, 1e-7);
  EXPECT_NEAR(s.ate.rmse_m, 0.0, 1e-7);
  EXPECT_NEAR(s.ate_unaligned.rmse_m, 0.0, 1e-7);
  // An explicit but wrong format is the reader's error.
  EXPECT_THROW(evaluate_files(file("est.tum"), file("gt.boreas"), TrajectoryFormat::kitti, config),
               IoError);
}

TEST_F(EvaluateFiles, ConfigIsCheckedBeforeAnyFileIsRead) {
  EvaluationConfig config;
  config.drift.step = 0;
  try {
    evaluate_files(file("missing-est.txt"), file("missing-gt.txt"), std::nullopt, config);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "step");
  }
  config.drift.step = 10;
  EXPECT_THROW(evaluate_files(file("missing-est.txt"), file("gt.txt"), std::nullopt, config),
               IoError);
  config.rpe_delta = 0;
  EXPECT_THROW(validate(config), ConfigError);
}

TEST(CombineSequences, PooledAndMeanOfSequences) {
  EvaluationConfig config;
  config.drift = {{100}, 10};
  const std::vector<SequenceEvaluation> seqs = {
      evaluate_sequence({{}, test::straight_line(301, 1.0, 1.01)}, {{}, test::straight_line(301)},
                        config),
      evaluate_sequence({{}, test::straight_line(601, 1.0, 1.03)}, {{}, test::straight_line(601)},
                        config),
      evaluate_sequence({{}, test::straight_line(20)}, {{}, test::straight_line(20)}, config)};
  const CombinedEvaluation c = combine_sequences(seqs);
  EXPECT_EQ(c.sequences, 3u);
  EXPECT_EQ(c.frames, 922u);
  EXPECT_DOUBLE_EQ(c.length_m, 919.0);
  EXPECT_NEAR(*c.drift.pooled.trans_err_pct, (20 * 1.01 + 50 * 3.03) / 70.0, 1e-9);
  EXPECT_NEAR(*c.drift.mean_of_sequences.trans_err_pct, 2.02, 1e-9);
  // RPE over all 919 pairs: 300 of 0.01 m, 600 of 0.03 m, 19 of 0.
  EXPECT_EQ(c.rpe_pairs, 919u);
  EXPECT_NEAR(*c.rpe_trans_mean_m, (300 * 0.01 + 600 * 0.03) / 919.0, 1e-12);
  EXPECT_NEAR(*c.rpe_trans_rmse_m, std::sqrt((300 * 1e-4 + 600 * 9e-4) / 919.0), 1e-12);
  double ate2 = 0;
  for (const auto& s : seqs) ate2 += s.ate.rmse_m * s.ate.rmse_m * static_cast<double>(s.frames);
  EXPECT_NEAR(c.ate_m, std::sqrt(ate2 / 922.0), 1e-12);

  const nlohmann::json j = to_json(c, seqs);
  EXPECT_EQ(j["drift_average"], "pooled");
  EXPECT_NEAR(j["trans_err_pct"].get<double>(), (20 * 1.01 + 50 * 3.03) / 70.0, 1e-9);
  EXPECT_NEAR(j["mean_of_sequences"]["trans_err_pct"].get<double>(), 2.02, 1e-9);
  EXPECT_EQ(j["mean_of_sequences"]["sequences"], 2);
  ASSERT_EQ(j["sequences"].size(), 3u);
  EXPECT_TRUE(j["sequences"][2]["trans_err_pct"].is_null());  // 19 m: no segment, not 0
  EXPECT_TRUE(j["sequences"][2]["rot_err_deg_per_100m"].is_null());
  EXPECT_THROW(combine_sequences({}), InputError);
}

}  // namespace
}  // namespace bfar::eval
