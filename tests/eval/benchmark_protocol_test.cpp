// The benchmark protocol (eval/benchmark_protocol.hpp) on two short
// simulated sequences: the learned (a, b) is the sweep's best on the first
// sequence, computed here by hand from one-off runs, and every result row
// equals running its detector on its sequence alone; the choice rule and the
// errors on their own.
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <vector>

#include "bfar/core/error.hpp"
#include "bfar/eval/benchmark_detectors.hpp"
#include "bfar/eval/benchmark_protocol.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"
#include "grid_test_support.hpp"

namespace bfar::eval {
namespace {

class BenchmarkProtocol : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    first_ = new io::Sequence(io::Sequence::open(test::grid_test_sequence(1)));
    second_ = new io::Sequence(io::Sequence::open(test::grid_test_sequence(2)));
  }
  static void TearDownTestSuite() {
    delete first_;
    delete second_;
  }

  static BenchmarkConfig config() {
    BenchmarkConfig c;
    c.odometry = test::test_odometry();
    c.fixed = {paper_bfar(), cfar_at(1e-2)};
    c.sweep = {bfar_with(3, 60), bfar_with(1, 20), bfar_with(0.5, 30)};
    c.frames = 12;
    c.evaluation = test::short_evaluation();
    c.threads = 2;
    return c;
  }
  static std::vector<BenchmarkSequence> sequences() {
    return {{"one", first_}, {"two", second_}};
  }
  // `detector` on `sequence` alone, as the protocol should run it.
  static RunResult by_hand(const io::Sequence& sequence, const NamedDetector& detector) {
    RunOptions options;
    options.odometry = test::test_odometry();
    options.odometry.features.detector = detector.config;
    options.end = 12;
    options.evaluation = test::short_evaluation();
    return run_sequence(sequence, options);
  }
  static void expect_same(const RunResult& got, const RunResult& want) {
    EXPECT_EQ(got.frames, want.frames);
    EXPECT_EQ(got.degenerate, want.degenerate);
    EXPECT_EQ(got.mean_detections, want.mean_detections);
    ASSERT_EQ(got.estimate.size(), want.estimate.size());
    for (std::size_t i = 0; i < got.estimate.size(); ++i) {
      EXPECT_EQ(got.estimate.poses[i].x, want.estimate.poses[i].x) << i;
      EXPECT_EQ(got.estimate.poses[i].y, want.estimate.poses[i].y) << i;
      EXPECT_EQ(got.estimate.poses[i].yaw, want.estimate.poses[i].yaw) << i;
    }
    ASSERT_EQ(got.evaluation.has_value(), want.evaluation.has_value());
    if (got.evaluation) {
      EXPECT_EQ(got.evaluation->drift.overall.trans_err_pct,
                want.evaluation->drift.overall.trans_err_pct);
      EXPECT_EQ(got.evaluation->ate.rmse_m, want.evaluation->ate.rmse_m);
    }
  }

  static inline io::Sequence* first_ = nullptr;
  static inline io::Sequence* second_ = nullptr;
};

TEST_F(BenchmarkProtocol, LearnsOnTheFirstSequenceAndMatchesOneOffRuns) {
  const BenchmarkConfig c = config();
  std::atomic<std::size_t> scans{0};
  BenchmarkConfig counted = c;
  counted.on_scan = [&] { ++scans; };
  const BenchmarkResult result = run_benchmark(sequences(), counted);
  // 2 fixed x 2 sequences + 3 sweep on the first + 1 learned on the second.
  EXPECT_EQ(scans.load(), 8u * 12u);
  EXPECT_EQ(benchmark_scans(sequences(), c), 8u * 12u);

  // The learned detector: the sweep's best on "one", by hand.
  std::vector<DetectorRun> sweep;
  for (const auto& d : c.sweep) sweep.push_back({"one", d, by_hand(*first_, d)});
  const std::size_t best = best_sweep_run(sweep);
  ASSERT_TRUE(sweep[best].result.evaluation);
  ASSERT_TRUE(sweep[best].result.evaluation->drift.overall.trans_err_pct);
  for (const auto& r : sweep) {
    if (r.result.evaluation && r.result.evaluation->drift.overall.trans_err_pct) {
      EXPECT_LE(*sweep[best].result.evaluation->drift.overall.trans_err_pct,
                *r.result.evaluation->drift.overall.trans_err_pct);
    }
  }
  EXPECT_EQ(result.best, best);
  ASSERT_EQ(result.sweep.size(), c.sweep.size());
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    EXPECT_EQ(result.sweep[i].sequence, "one");
    EXPECT_EQ(result.sweep[i].detector.name, c.sweep[i].name);
    expect_same(result.sweep[i].result, sweep[i].result);
  }

  // The learned detector on both sequences, renamed.
  ASSERT_EQ(result.learned.size(), 2u);
  for (const auto& r : result.learned) {
    EXPECT_EQ(r.detector.name, "bfar-best");
    EXPECT_EQ(r.detector.description, c.sweep[best].description + " (learned on one)");
    EXPECT_EQ(r.detector.config.scale, c.sweep[best].config.scale);
    EXPECT_EQ(r.detector.config.offset, c.sweep[best].config.offset);
  }
  EXPECT_EQ(result.learned[0].sequence, "one");
  EXPECT_EQ(result.learned[1].sequence, "two");
  expect_same(result.learned[0].result, sweep[best].result);
  expect_same(result.learned[1].result, by_hand(*second_, c.sweep[best]));

  // The fixed detectors on every sequence.
  ASSERT_EQ(result.fixed.size(), 2u);
  const io::Sequence* seqs[] = {first_, second_};
  for (std::size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(result.fixed[s].size(), c.fixed.size());
    for (std::size_t d = 0; d < c.fixed.size(); ++d) {
      EXPECT_EQ(result.fixed[s][d].sequence, s == 0 ? "one" : "two");
      EXPECT_EQ(result.fixed[s][d].detector.name, c.fixed[d].name);
      expect_same(result.fixed[s][d].result, by_hand(*seqs[s], c.fixed[d]));
    }
  }
}

TEST_F(BenchmarkProtocol, OneSequenceRunsTheSweepOnlyThere) {
  BenchmarkConfig c = config();
  c.fixed = {};
  c.sweep = {bfar_with(1, 20)};
  const BenchmarkResult result = run_benchmark({{"one", first_}}, c);
  EXPECT_EQ(result.best, 0u);
  ASSERT_EQ(result.learned.size(), 1u);
  EXPECT_TRUE(result.fixed.front().empty());
  expect_same(result.learned[0].result, by_hand(*first_, c.sweep[0]));
}

// A run with the given metrics (nullopt: missing), nothing else.
DetectorRun with_metrics(std::optional<double> trans, std::optional<double> rot, double ate) {
  DetectorRun r;
  r.result.evaluation = SequenceEvaluation{};
  r.result.evaluation->drift.overall.trans_err_pct = trans;
  r.result.evaluation->drift.overall.rot_err_deg_per_100m = rot;
  r.result.evaluation->ate.rmse_m = ate;
  return r;
}

TEST(BestSweepRun, DriftThenRotationThenAteFirstOnTies) {
  EXPECT_EQ(best_sweep_run({with_metrics(2.0, 1.0, 1.0), with_metrics(1.0, 9.0, 9.0)}), 1u);
  EXPECT_EQ(best_sweep_run({with_metrics(1.0, 2.0, 1.0), with_metrics(1.0, 1.0, 9.0)}), 1u);
  EXPECT_EQ(best_sweep_run({with_metrics(1.0, 1.0, 2.0), with_metrics(1.0, 1.0, 1.0)}), 1u);
  EXPECT_EQ(best_sweep_run({with_metrics(1.0, 1.0, 1.0), with_metrics(1.0, 1.0, 1.0)}), 0u);
  // Missing drift counts as infinite: a short sequence is ranked by ATE.
  EXPECT_EQ(best_sweep_run({with_metrics(std::nullopt, std::nullopt, 0.5),
                            with_metrics(50.0, 1.0, 9.0)}),
            1u);
  EXPECT_EQ(best_sweep_run({with_metrics(std::nullopt, std::nullopt, 0.5),
                            with_metrics(std::nullopt, std::nullopt, 0.2)}),
            1u);
  // No evaluation at all (no ground truth) loses to any evaluated run.
  EXPECT_EQ(best_sweep_run({DetectorRun{}, with_metrics(std::nullopt, std::nullopt, 3.0)}), 1u);
  EXPECT_THROW(best_sweep_run({}), ConfigError);
}

TEST_F(BenchmarkProtocol, RejectsWhatItCannotRunBeforeAnyWork) {
  const auto field_of = [](const std::vector<BenchmarkSequence>& seqs, const BenchmarkConfig& c) {
    try {
      run_benchmark(seqs, c);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of({}, config()), "sequences");
  EXPECT_EQ(field_of({{"none", nullptr}}, config()), "sequence");
  BenchmarkConfig no_sweep = config();
  no_sweep.sweep.clear();
  EXPECT_EQ(field_of(sequences(), no_sweep), "sweep");
  std::atomic<std::size_t> scans{0};
  BenchmarkConfig bad = config();
  bad.sweep.back().config.train = 0;  // an invalid detector, last in the plan
  bad.on_scan = [&] { ++scans; };
  EXPECT_THROW(run_benchmark(sequences(), bad), ConfigError);
  EXPECT_EQ(scans.load(), 0u);  // nothing ran
}

}  // namespace
}  // namespace bfar::eval
