// `mpirun -np 2 bfar grid`: the same rows as the threaded run, resume under
// MPI, a failing job that ends every rank with the error on rank 0, setup
// errors (ranks that disagree, rank 0's store unreadable), and a worker rank
// killed mid-grid.
// Built only when MPI was found (BFAR_HAVE_MPI). OpenMPI as root needs
// --allow-run-as-root; --oversubscribe lets 2 ranks start on any machine.
// `timeout` bounds a run that would hang.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bfar/eval/grid/row.hpp"
#include "bfar/eval/grid/store.hpp"
#include "grid_test_support.hpp"

namespace bfar::eval {
namespace {

using test::GridScratchTest;
namespace fs = std::filesystem;

class GridMpi : public GridScratchTest {
 protected:
  static void SetUpTestSuite() {
    s1_ = test::grid_test_sequence(1).string();
    s2_ = test::grid_test_sequence(2).string();
  }
  test::CommandResult mpirun(const std::string& args) {
    return test::run_command("timeout 300 " + std::string(BFAR_MPIEXEC) +
                                 " --allow-run-as-root --oversubscribe -np 2 " + BFAR_EXE + " " +
                                 args);
  }
  test::CommandResult bfar(const std::string& args) {
    return test::run_command(std::string(BFAR_EXE) + " " + args);
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
  static inline std::string s1_, s2_;
};

TEST_F(GridMpi, TwoRanksGiveTheRowsOfTheThreadedRun) {
  const std::string grid = "grid " + s1_ + " " + s2_ +
                           " --a 0.5,1 --b 20 --lengths 10,20 --step 2 --quiet --no-plot --json";
  auto threaded = bfar(grid + " --threads 2 --out " + out("threads"));
  ASSERT_EQ(threaded.status, 0) << threaded.err;
  auto mpi = mpirun(grid + " --out " + out("mpi"));
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  const auto j = nlohmann::json::parse(mpi.out);  // rank 0 alone prints
  EXPECT_EQ(j["mpi_ranks"], 2);
  EXPECT_EQ(j["jobs_run"], 4);
  // The same cells and metrics (run statistics such as hz differ run to run).
  const auto without_hz = [](nlohmann::json results) {
    for (auto& cell : results)
      for (auto& seq : cell["sequences"]) seq.erase("hz");
    return results;
  };
  EXPECT_EQ(without_hz(j["results"]), without_hz(nlohmann::json::parse(threaded.out)["results"]));

  const GridStore t(dir_ / "threads" / "grid.csv"), m(dir_ / "mpi" / "grid.csv");
  ASSERT_EQ(t.size(), 4u);
  ASSERT_EQ(m.size(), 4u);
  for (const GridRow& row : t.rows()) {
    const auto other = m.find(row);
    ASSERT_TRUE(other) << format_grid_row(row);
    EXPECT_TRUE(other->same_result(row)) << format_grid_row(row) << "\n"
                                         << format_grid_row(*other);
  }
  // Resumed under MPI: nothing left to run.
  mpi = mpirun(grid + " --out " + out("mpi"));
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  EXPECT_EQ(nlohmann::json::parse(mpi.out)["jobs_run"], 0);
}

TEST_F(GridMpi, AFailingJobEndsEveryRankWithItsError) {
  // A copy of a sequence with one truncated scan.
  const fs::path bad = dir_ / "bad";
  fs::copy(s1_, bad, fs::copy_options::recursive);
  std::vector<fs::path> scans;
  for (const auto& e : fs::directory_iterator(bad / "radar")) scans.push_back(e.path());
  std::sort(scans.begin(), scans.end());
  const std::string bytes = test::read_text(scans[5]);
  {
    std::ofstream outf(scans[5], std::ios::binary | std::ios::trunc);
    outf << bytes.substr(0, bytes.size() / 3);
  }
  const auto r = mpirun("grid " + bad.string() +
                        " --a 0.5,1,2 --b 20 --lengths 10,20 --step 2 --quiet --out " +
                        out("mpi"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, 124) << "timed out";
  EXPECT_NE(r.err.find(scans[5].filename().string()), std::string::npos) << r.err;
}

TEST_F(GridMpi, SetupErrorsEndEveryRankWithTheReason) {
  const std::string common =
      " --b 20 --lengths 10,20 --step 2 --quiet --no-plot --out " + out("mpi");
  // Rank 1 was given another grid (nodes that see different options or files).
  const std::string script = "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then A=0.5,2; else A=0.5,1; "
                             "fi; exec " + std::string(BFAR_EXE) + " grid " + s1_ + " --a $A" +
                             common;
  auto r = test::run_command("timeout 300 " + std::string(BFAR_MPIEXEC) +
                             " --allow-run-as-root --oversubscribe -np 2 sh -c '" + script + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, 124) << "timed out";
  EXPECT_NE(r.err.find("do not have the same grid"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "mpi" / "grid.csv"));  // no job ran
  // Rank 0 cannot open its result file (a folder where grid.csv should be).
  fs::create_directories(dir_ / "bad" / "grid.csv" / "x");
  r = mpirun("grid " + s1_ + " --a 0.5 --b 20 --lengths 10,20 --step 2 --quiet --out " + out("bad"));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, 124) << "timed out";
  EXPECT_NE(r.err.find("grid.csv"), std::string::npos) << r.err;
}

TEST_F(GridMpi, ADeadWorkerRankIsReportedAndTheFinishedRowsAreKept) {
  // OpenMPI's runtime ends the whole job when a rank dies (no ULFM), before
  // rank 0 could learn of it through MPI: the report is mpirun's, naming the
  // rank, and what the coordinator can guarantee is that every row it
  // received is already on disk (grid.csv rewritten atomically per row), so
  // a resumed run computes only the rest.
  const fs::path pid_file = dir_ / "rank1.pid";
  const std::string args = "grid " + s1_ + " " + s2_ +
                           " --a 0.5,1 --b 20 --lengths 10,20 --step 2 --quiet --no-plot "
                           "--json --out " + out("mpi");
  const std::string rank_script = "if [ \"$OMPI_COMM_WORLD_RANK\" = 1 ]; then echo $$ > " +
                                  pid_file.string() + "; fi; exec " + BFAR_EXE + " " + args;
  const auto run = ::bfar::test::start_command(
      "timeout 300 " + std::string(BFAR_MPIEXEC) +
          " --allow-run-as-root --oversubscribe -np 2 sh -c '" + rank_script + "'",
      dir_);
  const fs::path csv = dir_ / "mpi" / "grid.csv";
  ASSERT_GE(test::wait_for_rows(csv, 1, run), 1u) << test::read_text(run.err);
  const std::string pid_text = test::read_text(pid_file);
  ASSERT_FALSE(pid_text.empty());
  ASSERT_EQ(::kill(std::stoi(pid_text), SIGKILL), 0);
  // mpirun may pass the rank's death on as its own status (128 + 9).
  const auto r = ::bfar::test::finish_command(run, ::bfar::test::kAnySignal);
  EXPECT_TRUE(r.status != 0 || r.signal != 0);
  EXPECT_NE(r.status, 124) << "timed out: the dead rank hung the job";
  EXPECT_NE(r.err.find("rank 1"), std::string::npos) << r.err;
  std::printf("mpirun: status %d, signal %d; %s", r.status, r.signal,
              r.err.substr(r.err.find("rank 1") > 80 ? r.err.find("rank 1") - 80 : 0, 200).c_str());
  const GridStore kept(csv);
  const std::size_t done = kept.size();
  std::printf("\nrows kept after rank 1 died: %zu of 4\n", done);
  EXPECT_GE(done, 1u);
  EXPECT_LT(done, 4u);
  // Resumed on threads: only the missing jobs run, the kept rows stay.
  const auto resumed = bfar(args + " --threads 2");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(resumed.out)["jobs_run"], 4 - done);
  EXPECT_EQ(GridStore(csv).size(), 4u);
}

}  // namespace
}  // namespace bfar::eval
