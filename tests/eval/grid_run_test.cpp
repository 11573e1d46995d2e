// Grid jobs against one-off odometry runs, resume after an interruption,
// refusal of rows of another configuration, the fingerprint, the
// mean-of-sequences aggregation, the best cell, the JSON and the heat map.
// Sequences: two 16-scan urban simulations (grid_test_support.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>

#include "bfar/eval/grid/fingerprint.hpp"
#include "bfar/eval/grid/runner.hpp"
#include "bfar/eval/grid/store.hpp"
#include "bfar/eval/grid/summary.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/core/error.hpp"
#include "grid_test_support.hpp"

namespace bfar::eval {
namespace {

using test::GridScratchTest;

class GridRunTest : public GridScratchTest {
 protected:
  static void SetUpTestSuite() {
    seq1_ = std::make_unique<io::Sequence>(io::Sequence::open(test::grid_test_sequence(1)));
    seq2_ = std::make_unique<io::Sequence>(io::Sequence::open(test::grid_test_sequence(2)));
  }
  static void TearDownTestSuite() {
    seq1_.reset();
    seq2_.reset();
  }
  static std::unique_ptr<io::Sequence> seq1_, seq2_;
};
std::unique_ptr<io::Sequence> GridRunTest::seq1_, GridRunTest::seq2_;

// A row with made-up metrics for job j (no odometry run).
GridRow fake_row(const Grid& grid, std::size_t j, std::optional<double> trans) {
  GridRow r = grid.key_row(j);
  r.trans_err_pct = trans;
  r.rot_err_deg_per_100m = trans ? std::optional(*trans / 10) : std::nullopt;
  r.ate_m = 0.5 + static_cast<double>(j);
  r.frames = test::kGridTestFrames;
  return r;
}

// Every job of a 2 x 1 grid on two sequences, run on 2 workers over cached
// scans, equals the one-off run_sequence of the same detector built by hand
// (run with detection on 2 threads, which must not matter either); so do
// jobs streamed from the files (no scan cache).
TEST_F(GridRunTest, JobsEqualOneOffRuns) {
  GridSpec spec = test::small_spec();
  spec.b = {20.0};
  const Grid grid(test::setup_for({seq1_.get(), seq2_.get()}, spec));
  ASSERT_EQ(grid.jobs(), 4u);
  EXPECT_TRUE(grid.cached(0) && grid.cached(1));
  GridSetup streamed_setup = test::setup_for({seq1_.get(), seq2_.get()}, spec);
  streamed_setup.scan_cache_bytes = 0;
  const Grid streamed(std::move(streamed_setup));
  EXPECT_FALSE(streamed.cached(0) || streamed.cached(1));
  GridStore store(dir_ / "grid.csv");
  GridRunOptions options;
  options.threads = 2;
  std::atomic<std::size_t> scans{0};
  options.progress = [&](std::size_t n) { scans += n; };
  const GridOutcome outcome = run_grid(grid, store, options);
  EXPECT_EQ(outcome.jobs_total, 4u);
  EXPECT_EQ(outcome.jobs_run, 4u);
  EXPECT_EQ(outcome.workers, 2u);
  EXPECT_EQ(scans.load(), 4 * test::kGridTestFrames);
  ASSERT_EQ(outcome.rows.size(), 4u);
  EXPECT_EQ(store.size(), 4u);

  const io::Sequence* seqs[] = {seq1_.get(), seq2_.get()};
  for (std::size_t j = 0; j < 4; ++j) {
    const double a = j < 2 ? 0.5 : 1.0;
    const io::Sequence& seq = *seqs[j % 2];
    RunOptions one_off;
    one_off.odometry = test::test_odometry();
    one_off.odometry.features.detector = GridSpec::paper_window();
    one_off.odometry.features.detector.scale = a;
    one_off.odometry.features.detector.offset = 20.0;
    one_off.evaluation = test::short_evaluation();
    one_off.threads = 2;
    const RunResult r = run_sequence(seq, one_off);
    ASSERT_TRUE(r.evaluation);
    const GridRow& row = outcome.rows[j];
    SCOPED_TRACE("job " + std::to_string(j));
    EXPECT_EQ(row.a, a);
    EXPECT_EQ(row.b, 20.0);
    EXPECT_EQ(row.sequence, seq.root().filename().string());
    EXPECT_EQ(row.frames, test::kGridTestFrames);
    EXPECT_EQ(row.frames, r.frames);
    EXPECT_EQ(row.degenerate, r.degenerate);
    ASSERT_TRUE(row.trans_err_pct);
    EXPECT_EQ(*row.trans_err_pct, *r.evaluation->drift.overall.trans_err_pct);
    EXPECT_EQ(*row.rot_err_deg_per_100m, *r.evaluation->drift.overall.rot_err_deg_per_100m);
    EXPECT_EQ(*row.ate_m, r.evaluation->ate.rmse_m);
    EXPECT_EQ(*row.ate_unaligned_m, r.evaluation->ate_unaligned.rmse_m);
    EXPECT_EQ(row.detections_per_scan, r.mean_detections);
    // Stored as it was computed.
    EXPECT_TRUE(GridStore(dir_ / "grid.csv").find(row)->same_result(row));
    if (j == 0 || j == 3) {
      EXPECT_TRUE(streamed.run(j).same_result(row));
    }
  }
  // The detector matters: different cells give different detections.
  EXPECT_NE(outcome.rows[0].detections_per_scan, outcome.rows[2].detections_per_scan);
}

// A run interrupted in its second job keeps the first; the next run computes
// only the rest and reports the stored row unchanged.
TEST_F(GridRunTest, InterruptedGridResumes) {
  GridSpec spec = test::small_spec();
  spec.a = {1.0};
  const Grid grid(test::setup_for({seq1_.get()}, spec));  // 2 jobs
  const auto path = dir_ / "grid.csv";
  {
    GridStore store(path);
    GridRunOptions options;
    options.threads = 1;
    std::size_t scans = 0;
    options.progress = [&](std::size_t n) {
      scans += n;
      if (scans == test::kGridTestFrames + 5) throw std::runtime_error("interrupted");
    };
    EXPECT_THROW(run_grid(grid, store, options), std::runtime_error);
  }
  GridStore store(path);
  ASSERT_EQ(store.size(), 1u);  // the finished job, written before the interruption
  const GridRow first = store.rows()[0];
  const GridPlan plan = plan_grid(grid, store);
  EXPECT_EQ(plan.pending.size(), 1u);
  EXPECT_EQ(plan.pending_scans, test::kGridTestFrames);

  GridRunOptions options;
  options.threads = 2;
  const GridOutcome resumed = run_grid(grid, store, options);
  EXPECT_EQ(resumed.jobs_run, 1u);
  EXPECT_EQ(resumed.jobs_total, 2u);
  ASSERT_EQ(resumed.rows.size(), 2u);
  const std::size_t reused = resumed.rows[0].same_key(first) ? 0 : 1;
  EXPECT_TRUE(resumed.rows[reused].same_result(first));
  EXPECT_EQ(resumed.rows[reused].wall_s, first.wall_s);  // not recomputed
  EXPECT_EQ(GridStore(path).size(), 2u);

  const GridOutcome again = run_grid(grid, store, options);
  EXPECT_EQ(again.jobs_run, 0u);
  for (std::size_t j = 0; j < 2; ++j) EXPECT_TRUE(again.rows[j].same_result(resumed.rows[j]));
}

TEST_F(GridRunTest, RowsOfAnotherConfigurationAreRefused) {
  const Grid grid(test::setup_for({seq1_.get(), seq2_.get()}));
  const auto path = dir_ / "grid.csv";
  GridStore store(path);
  for (std::size_t j = 0; j < grid.jobs(); ++j) store.put(fake_row(grid, j, 1.0 + static_cast<double>(j)));
  // A grid of the same cells whose other settings (frames) differ.
  GridSetup setup = test::setup_for({seq1_.get(), seq2_.get()});
  setup.frames = 12;
  const Grid shorter(std::move(setup));
  try {
    plan_grid(shorter, store);
    ADD_FAILURE() << "rows of another configuration were accepted";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path.string());
    EXPECT_NE(std::string(e.what()).find("another configuration"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("restart"), std::string::npos);
  }
  // The original grid reuses every row and runs nothing.
  const GridOutcome outcome = run_grid(grid, store);
  EXPECT_EQ(outcome.jobs_run, 0u);
  for (std::size_t j = 0; j < grid.jobs(); ++j)
    EXPECT_TRUE(outcome.rows[j].same_result(fake_row(grid, j, 1.0 + static_cast<double>(j))));
  // Rows of other keys stay in the file, and do not disturb a smaller grid.
  GridSpec small = test::small_spec();
  small.b = {15.0};
  const Grid subset(test::setup_for({seq1_.get(), seq2_.get()}, small));
  EXPECT_TRUE(plan_grid(subset, store).pending.empty());
  EXPECT_EQ(store.size(), 8u);
}

TEST_F(GridRunTest, FingerprintCoversEverythingButTheCell) {
  const auto fp = [&](const GridSetup& s) { return Grid(s).fingerprint(0); };
  const GridSetup base = test::setup_for({seq1_.get()});
  const std::string reference = fp(base);
  EXPECT_EQ(reference.size(), 16u);
  GridSetup s = base;
  s.spec.a = {2.0, 3.0};
  s.spec.b = {40.0};
  s.sequences[0].odometry.features.backend = "scalar";
  EXPECT_EQ(fp(s), reference) << "a, b and the backend are not part of it";
  s = base;
  s.frames = 12;
  EXPECT_NE(fp(s), reference);
  s.frames = 16;  // all of it: the same scans as no limit
  EXPECT_EQ(fp(s), reference);
  s = base;
  s.sequences[0].odometry.surface.grid_resolution_m = 3.5;
  EXPECT_NE(fp(s), reference);
  s = base;
  s.sequences[0].odometry.surface.keyframe_resample_factor = 3.0;
  EXPECT_NE(fp(s), reference);
  EXPECT_NE(Grid(s).fingerprint_text(0).find("odometry.keyframe_resample_factor=3\n"),
            std::string::npos);
  // Unset, the line is absent: grids stored before the field keep their fingerprint.
  EXPECT_EQ(Grid(base).fingerprint_text(0).find("keyframe_resample_factor"), std::string::npos);
  s = base;
  s.sequences[0].odometry.registration.max_rounds = 3;
  EXPECT_NE(fp(s), reference);
  s = base;
  s.spec.detector.train = 12;
  EXPECT_NE(fp(s), reference);
  s = base;
  s.spec.detector.domain = Domain::power;
  EXPECT_NE(fp(s), reference);
  s = base;
  s.evaluation.drift.step = 3;
  EXPECT_NE(fp(s), reference);
  EXPECT_NE(Grid(test::setup_for({seq2_.get()})).fingerprint(0), reference);
  // The text is readable and names the sequence.
  EXPECT_NE(Grid(base).fingerprint_text(0).find("sequence.name=urban-seed1\n"),
            std::string::npos);
  EXPECT_EQ(fingerprint_of(""), "cbf29ce484222325");  // the FNV-1a offset basis
}

TEST_F(GridRunTest, ScanCacheKeepsToItsBudget) {
  GridSetup s = test::setup_for({seq1_.get(), seq2_.get()});
  s.scan_cache_bytes = 400 * 3768 * test::kGridTestFrames;  // one sequence
  const Grid grid(std::move(s));
  EXPECT_TRUE(grid.cached(0));
  EXPECT_FALSE(grid.cached(1));
}

TEST_F(GridRunTest, SetupErrors) {
  GridSetup s = test::setup_for({seq1_.get(), seq1_.get()});
  try {
    Grid grid(s);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "sequence");
  }
  EXPECT_THROW(Grid(test::setup_for({})), ConfigError);
  s = test::setup_for({seq1_.get()});
  s.frames = 0;
  EXPECT_THROW(Grid{s}, ConfigError);
  s = test::setup_for({seq1_.get()});
  s.spec.b.clear();
  EXPECT_THROW(Grid{s}, ConfigError);
  s = test::setup_for({seq1_.get()});
  s.evaluation.drift.step = 0;
  EXPECT_THROW(Grid{s}, ConfigError);
  GridStore store(dir_ / "grid.csv");
  GridRunOptions options;
  options.threads = 5000;
  EXPECT_THROW(run_grid(Grid(test::setup_for({seq1_.get()})), store, options), ConfigError);
}

// Cells are the mean over sequences; a missing value empties the cell; the
// best cell is the smallest (first on a tie).
TEST_F(GridRunTest, CellsAverageSequencesAndTheBestIsTheSmallest) {
  const Grid grid(test::setup_for({seq1_.get(), seq2_.get()}));
  std::vector<GridRow> rows;
  // cell p on sequence s: trans = 1 + p + 2 s, except cell 1 on sequence 1.
  for (std::size_t j = 0; j < grid.jobs(); ++j) {
    const std::size_t p = j / 2, s = j % 2;
    rows.push_back(fake_row(grid, j, p == 1 && s == 1 ? std::nullopt
                                                      : std::optional(1.0 + static_cast<double>(p + 2 * s))));
  }
  rows[6].trans_err_pct = 0.5;  // cell 3: (0.5 + 6) / 2 = 3.25
  rows[7].trans_err_pct = 0.0;
  const auto cells = grid_cells(grid, rows);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_DOUBLE_EQ(*cells[0].trans_err_pct, 2.0);  // (1 + 3) / 2
  EXPECT_FALSE(cells[1].trans_err_pct);
  EXPECT_DOUBLE_EQ(*cells[2].trans_err_pct, 4.0);
  EXPECT_DOUBLE_EQ(*cells[3].trans_err_pct, 0.25);
  EXPECT_DOUBLE_EQ(*cells[0].ate_m, 1.0);  // (0.5 + 1.5) / 2
  EXPECT_EQ(best_cell(cells, GridMetric::trans), 3u);
  EXPECT_EQ(best_cell(cells, GridMetric::ate), 0u);
  // Learning on sequence 0 only (the cross-validation of bfar experiments).
  const auto first = grid_cells(grid, rows, {0});
  EXPECT_DOUBLE_EQ(*first[1].trans_err_pct, 2.0);
  EXPECT_EQ(best_cell(first, GridMetric::trans), 3u);  // 0.5
  EXPECT_EQ(best_cell(grid_cells(grid, rows, {1}), GridMetric::trans), 3u);
  // Ties go to the first cell.
  rows[7].trans_err_pct = 3.5;  // cell 3 = 2.0, as cell 0
  EXPECT_EQ(best_cell(grid_cells(grid, rows), GridMetric::trans), 0u);
  EXPECT_THROW(grid_cells(grid, std::span(rows).first(3)), InputError);
  EXPECT_THROW(grid_cells(grid, rows, {2}), InputError);

  GridOutcome outcome;
  outcome.rows = rows;
  outcome.jobs_total = 8;
  outcome.jobs_run = 3;
  const auto j = grid_json(grid, outcome, GridMetric::trans);
  EXPECT_EQ(j["jobs_total"], 8);
  EXPECT_EQ(j["jobs_run"], 3);
  EXPECT_EQ(j["jobs_reused"], 5);
  EXPECT_EQ(j["aggregation"], "mean of sequences");
  ASSERT_EQ(j["results"].size(), 4u);
  EXPECT_TRUE(j["results"][1]["trans_err_pct"].is_null());
  EXPECT_EQ(j["results"][1]["sequences"].size(), 2u);
  EXPECT_EQ(j["best"]["a"], 0.5);
  EXPECT_EQ(j["best"]["b"], 15.0);
  EXPECT_DOUBLE_EQ(j["best"]["trans_err_pct"].get<double>(), 2.0);
  EXPECT_TRUE(j["best"]["pfa_ub"].is_null());
}

TEST_F(GridRunTest, HeatMapIsAPng) {
  GridSpec spec = test::small_spec();
  spec.a.clear();
  spec.pfa_ub = {1e-2, 1e-4};
  const Grid grid(test::setup_for({seq1_.get()}, spec));
  std::vector<GridRow> rows;
  for (std::size_t j = 0; j < grid.jobs(); ++j) rows.push_back(fake_row(grid, j, 1.0 + static_cast<double>(j)));
  const auto target = dir_ / "heatmap.png";
  plot_grid_heatmap(target, spec, grid_cells(grid, rows), GridMetric::trans);
  const std::string png = test::read_text(target);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // No cell with a value: an error, nothing written.
  for (auto& r : rows) r.trans_err_pct.reset();
  EXPECT_THROW(plot_grid_heatmap(dir_ / "empty.png", spec, grid_cells(grid, rows),
                                 GridMetric::trans),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "empty.png"));
}

}  // namespace
}  // namespace bfar::eval
