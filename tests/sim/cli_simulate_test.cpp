// `bfar simulate`, run against the built binary: the folder it writes, its
// summary, refusal of a non-empty folder, --force, and nothing left behind
// by a bad option.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../apps/cli_runner.hpp"
#include "bfar/io/oxford_png.hpp"
#include "sim_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Result = bfar::test::CliResult;
using bfar::test::slurp;

Result bfar(const std::string& args) { return bfar::test::run_bfar(args); }

int lines(const std::string& s) {
  int n = 0;
  for (const char c : s) n += c == '\n';
  return n;
}

class CliSimulate : public bfar::sim::test::ScratchDir {};

TEST_F(CliSimulate, WritesTheFolderAndAJsonSummary) {
  const fs::path out = dir_ / "seq";
  const Result r = bfar("simulate --out " + out.string() +
                        " --scenario open --frames 3 --seed 5 --threads 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["out"], out.string());
  EXPECT_EQ(j["scenario"], "open");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_DOUBLE_EQ(j["speed_mps"].get<double>(), 12.0);
  EXPECT_NEAR(j["length_m"].get<double>(), 3 * 0.25 * 12.0, 1e-6);
  // The rate is the scans over the time taken, both measured.
  EXPECT_GT(j["seconds"].get<double>(), 0.0);
  EXPECT_NEAR(j["scans_per_s"].get<double>() * j["seconds"].get<double>(), 3.0, 1e-6);
  EXPECT_EQ(lines(slurp(out / "radar.timestamps")), 3);
  EXPECT_EQ(lines(slurp(out / "gt" / "radar_odometry.csv")), 3);  // header + 2 pairs
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "radar")) {
    const bfar::ScanU8 scan = bfar::io::read_oxford_png(e.path());
    EXPECT_EQ(scan.azimuths, 400u);
    EXPECT_EQ(scan.bins, 3768u);
    // Named by the first azimuth's stamp, as real Oxford scans are.
    EXPECT_EQ(e.path().stem().string(), std::to_string(scan.timestamps_us.front()));
    ++pngs;
  }
  EXPECT_EQ(pngs, 3u);

  // Same seed, same files; the text summary names the folder.
  const fs::path again = dir_ / "again";
  const Result t =
      bfar("simulate --out " + again.string() + " --scenario open --frames 3 --seed 5");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find(again.string()), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("3 frames"), std::string::npos) << t.out;
  EXPECT_EQ(slurp(again / "gt" / "radar_odometry.csv"), slurp(out / "gt" / "radar_odometry.csv"));
  for (const auto& e : fs::directory_iterator(out / "radar"))
    EXPECT_EQ(slurp(e.path()), slurp(again / "radar" / e.path().filename()));
}

TEST_F(CliSimulate, RefusesANonEmptyFolderUnlessForced) {
  const fs::path out = dir_ / "seq";
  ASSERT_EQ(bfar("simulate --out " + out.string() + " --frames 2 --scenario tunnel").status, 0);
  const std::string before = slurp(out / "radar.timestamps");
  const Result r = bfar("simulate --out " + out.string() + " --frames 3 --scenario tunnel");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "radar.timestamps"), before);
  const Result f = bfar("simulate --out " + out.string() + " --frames 3 --scenario tunnel --force");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_EQ(lines(slurp(out / "radar.timestamps")), 3);
  EXPECT_EQ(bfar::sim::test::names_in(dir_), (std::vector<std::string>{"seq"}));
}

TEST_F(CliSimulate, BadOptionsLeaveNothingBehind) {
  const fs::path out = dir_ / "seq";
  const std::pair<std::string, std::string> cases[] = {
      {"--scenario moon", "--scenario"}, {"--frames 0", "--frames"},
      {"--length-m -5", "--length-m"},   {"--speed 0", "--speed"},
      {"--threads -1", "--threads"},     {"--frames 3 --length-m 10", "excludes"},
  };
  for (const auto& [args, word] : cases) {
    const Result r = bfar("simulate --out " + out.string() + " " + args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(word), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_TRUE(bfar::sim::test::names_in(dir_).empty()) << args;
  }
  EXPECT_NE(bfar("simulate --frames 2").status, 0);  // --out is required
}

}  // namespace
