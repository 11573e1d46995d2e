// `bfar grid` run against the built binary: the JSON and files, resume
// across invocations and after Ctrl-C, the Pfa_ub conventions, one-line errors naming the
// option for bad grids.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <string>

#include "bfar/eval/grid/row.hpp"
#include "bfar/eval/grid/store.hpp"
#include "grid_test_support.hpp"

namespace bfar::eval {
namespace {

using test::GridScratchTest;
namespace fs = std::filesystem;

class GridCli : public GridScratchTest {
 protected:
  static void SetUpTestSuite() {
    s1_ = test::grid_test_sequence(1).string();
    s2_ = test::grid_test_sequence(2).string();
  }
  test::CommandResult bfar(const std::string& args) {
    return test::run_command(std::string(BFAR_EXE) + " " + args);
  }
  std::string out(const std::string& name = "out") const { return (dir_ / name).string(); }
  static inline std::string s1_, s2_;
  static constexpr const char* kEval = " --lengths 10,20 --step 2 --quiet";
};

TEST_F(GridCli, JsonFilesAndResume) {
  const std::string args = "grid " + s1_ + " --a 0.5,1 --b 20" + kEval + " --threads 2 --out " +
                           out() + " --json";
  auto r = bfar(args);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jobs_total"], 2);
  EXPECT_EQ(j["jobs_run"], 2);
  EXPECT_EQ(j["metric"], "trans");
  EXPECT_EQ(j["mpi_ranks"], 0);
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][0]["a"], 0.5);
  EXPECT_EQ(j["results"][1]["a"], 1.0);
  for (const auto& cell : j["results"]) {
    EXPECT_EQ(cell["b"], 20.0);
    EXPECT_TRUE(cell["pfa_ub"].is_null());
    // A 16-scan urban drive: some error (a zero would mean the estimate was
    // compared with itself), but the odometry tracks it.
    EXPECT_GT(cell["trans_err_pct"].get<double>(), 0.0);
    EXPECT_LT(cell["trans_err_pct"].get<double>(), 10.0);
    EXPECT_GT(cell["rot_err_deg_per_100m"].get<double>(), 0.0);
    EXPECT_LT(cell["rot_err_deg_per_100m"].get<double>(), 10.0);
    EXPECT_GT(cell["ate_m"].get<double>(), 0.0);
    EXPECT_LT(cell["ate_m"].get<double>(), 1.0);
    EXPECT_EQ(cell["sequences"][0]["frames"], test::kGridTestFrames);
  }
  const double best = std::min(j["results"][0]["trans_err_pct"].get<double>(),
                               j["results"][1]["trans_err_pct"].get<double>());
  EXPECT_EQ(j["best"]["trans_err_pct"].get<double>(), best);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "heatmap_trans.png"));
  EXPECT_EQ(nlohmann::json::parse(test::read_text(dir_ / "out" / "grid.json"))["jobs_run"], 2);
  EXPECT_EQ(GridStore(dir_ / "out" / "grid.csv").size(), 2u);

  // Again: everything reused, the same numbers.
  r = bfar(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto again = nlohmann::json::parse(r.out);
  EXPECT_EQ(again["jobs_run"], 0);
  EXPECT_EQ(again["results"], j["results"]);
  // A larger grid runs only its new cells.
  r = bfar("grid " + s1_ + " --a 0.5,1 --b 20,30" + kEval + " --out " + out() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jobs_total"], 4);
  EXPECT_EQ(j["jobs_run"], 2);
  EXPECT_EQ(j["results"][0], again["results"][0]);  // (0.5, 20) reused
  // The text form names the best cell and the files.
  r = bfar("grid " + s1_ + " --a 0.5,1 --b 20,30" + kEval + " --out " + out() + " --metric ate");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("best: a = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 run, 4 reused of 4"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "heatmap_ate.png"));
}

TEST_F(GridCli, PaperConventionAndAnotherConfiguration) {
  // 2^-20 = (1 + a)^-20 at a = 1 (the paper's 9.5e-7).
  const std::string cell = " --pfa-ub 9.5367431640625e-07 --pfa-convention paper --b 20";
  const std::string short_eval = " --frames 8 --lengths 5,10 --step 2 --quiet --no-plot --json";
  auto r = bfar("grid " + s1_ + cell + short_eval + " --out " + out());
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["results"][0]["a"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["results"][0]["pfa_ub"], 9.5367431640625e-07);
  EXPECT_EQ(j["results"][0]["sequences"][0]["frames"], 8);
  EXPECT_EQ(j["pfa_convention"], "paper");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "heatmap_trans.png"));  // --no-plot
  // The same cell with other frames: refused, then recomputed with --restart.
  const std::string other = " --frames 10 --lengths 5,10 --step 2 --quiet --no-plot --json";
  r = bfar("grid " + s1_ + cell + other + " --out " + out());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("another configuration"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("grid.csv"), std::string::npos) << r.err;
  r = bfar("grid " + s1_ + cell + other + " --restart --out " + out());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["jobs_run"], 1);
  // Another sampling grid of the surface points is another configuration too.
  r = bfar("grid " + s1_ + cell + other + " --resample 2 --out " + out());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("another configuration"), std::string::npos) << r.err;
  // The exact convention: (1 + a/20)^-20 = 2^-20 at a = 20.
  r = bfar("grid " + s1_ + " --pfa-ub 9.5367431640625e-07 --b 20" + short_eval + " --out " +
           out("exact"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["results"][0]["a"].get<double>(), 20.0, 1e-9);
}

TEST_F(GridCli, CtrlCMidGridKeepsTheFinishedRowsAndResumeRunsTheRest) {
  // 4 jobs on one thread; Ctrl-C once the first row is on disk.
  const std::string args = "grid " + s1_ + " " + s2_ + " --a 0.5,1 --b 20" + kEval +
                           " --no-plot --threads 1 --json --out " + out();
  const auto run = ::bfar::test::start_command(std::string(BFAR_EXE) + " " + args, dir_);
  const fs::path csv = dir_ / "out" / "grid.csv";
  ASSERT_GE(test::wait_for_rows(csv, 1, run), 1u) << test::read_text(run.err);
  ASSERT_EQ(::kill(run.pid, SIGINT), 0);
  const auto stopped = ::bfar::test::finish_command(run, SIGINT);
  EXPECT_EQ(stopped.signal, SIGINT) << "finished before the interrupt: " << stopped.err;
  // Whatever instant it died at, grid.csv is whole: every row a finished job.
  const GridStore kept(csv);
  const std::size_t done = kept.size();
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 4u);
  const auto r = bfar(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["jobs_run"], 4 - done);
  const GridStore all(csv);
  EXPECT_EQ(all.size(), 4u);
  for (const GridRow& row : kept.rows()) {
    const auto again = all.find(row);
    ASSERT_TRUE(again);
    EXPECT_TRUE(again->same_result(row)) << "a kept row was recomputed or changed";
  }
}

TEST_F(GridCli, BadGridsGiveOneLineNamingTheOption) {
  const auto expect_error = [&](const std::string& args, const std::string& option,
                                const std::string& word) {
    const auto r = bfar("grid " + s1_ + " " + args + " --out " + out() + " --quiet");
    EXPECT_EQ(r.status, 1) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_EQ(r.err.rfind("bfar: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << args << ": " << r.err;
  };
  expect_error("--a '' --b 20", "--a", "empty");
  expect_error("--a 1", "--b", "empty");
  expect_error("--a 1,-0.5 --b 20", "--a = -0.5", ">= 0");
  expect_error("--a 1,x --b 20", "--a", "'x' is not a finite number");
  expect_error("--a 1,+-1 --b 20", "--a", "'+-1' is not a finite number");
  expect_error("--a 1,,2 --b 20", "--a", "empty item");
  expect_error("--a 1 --b 20,20", "--b = 20", "twice");
  expect_error("--a 1 --pfa-ub 1e-3 --b 20", "--a", "not both");
  expect_error("--pfa-ub 0,1e-3 --b 20", "--pfa-ub = 0", "(0, 1]");
  expect_error("--a 1 --b 20 --metric drift", "--metric = drift", "trans, rot or ate");
  expect_error("--a 1 --b 20 --pfa-convention sum", "--pfa-convention = sum", "exact or paper");
  expect_error("--a 1 --b 20 --train 0", "--train", "0");
  expect_error("--a 1 --b 20 --estimator xx", "--estimator = xx", "");
  expect_error("--a 1 --b 20 --frames 0", "--frames", "at least 1");
  expect_error("--a 1 --b 20 --step 0", "--step", "0");
  // Nothing was computed or written by a refused grid.
  EXPECT_FALSE(fs::exists(dir_ / "out" / "grid.csv"));
  const auto r = test::run_command(std::string(BFAR_EXE) + " grid " + out("missing") +
                                       " --a 1 --b 20 --out " + out());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(out("missing")), std::string::npos) << r.err;
}

}  // namespace
}  // namespace bfar::eval
