// `bfar odometry` on a dataset folder, run against the built binary: the
// files it writes, its JSON, agreement with `bfar eval` on those files,
// independence of --threads, and clear errors. The sequence is a short
// simulated urban drive written by `bfar simulate` once for the suite.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "../simulated_sequences.hpp"
#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Result = bfar::test::CliResult;
using bfar::test::count_lines;
using bfar::test::slurp;

Result bfar(const std::string& args) { return bfar::test::run_bfar(args); }

// One folder per process: ctest runs each test in its own process, in parallel.
fs::path scratch_root() {
  const char* env = std::getenv("BFAR_TEST_TMP");
  return fs::path(env != nullptr ? env : fs::temp_directory_path().string()) /
         ("cli-odometry-" + std::to_string(::getpid()));
}

constexpr int kFrames = 24;
// Bounds just above what cfear3 achieves on this sequence (see the printout), so
// that a regression fails them.
constexpr double kDriftBoundPct = 2.0, kAteBoundM = 0.25, kRpeBoundPct = 6.5;  // 1.54, 0.177, 5.39

class CliOdometry : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(scratch_root());
    fs::create_directories(scratch_root());
    // What `bfar simulate --scenario urban --frames 24 --seed 3` writes
    // (cli_simulate_test checks that command), simulated once for all the
    // suite's processes.
    sequence_ = bfar::test::cached_urban_sequence(3, kFrames, "urban-seq");
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_root()); }
  static fs::path sequence() { return sequence_; }
  static inline fs::path sequence_;
  static fs::path out(const std::string& name) { return scratch_root() / name; }
  // The JSON run of `bfar odometry SEQ --frames 8 --threads 1 --json` + extra
  // (null, with a failure, when the command fails).
  static nlohmann::json short_run(const std::string& extra) {
    const Result r = bfar("odometry " + sequence().string() + " --frames 8 --threads 1 --json" + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? nlohmann::json::parse(r.out)["runs"][0] : nlohmann::json();
  }
};

TEST_F(CliOdometry, WritesTrajectoriesAndMetricsAndPrintsJson) {
  const fs::path dir = out("run1");
  const Result r = bfar("odometry " + sequence().string() + " --out " + dir.string() +
                        " --lengths 10,20,30 --step 1 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& run = j["runs"][0];
  EXPECT_EQ(run["sequence"], "urban-seq");
  EXPECT_EQ(run["detector"], "kstrongest");  // cfear3's own filter
  EXPECT_EQ(run["frames"], kFrames);
  for (const char* key : {"trans_err_pct", "rot_err_deg_per_100m", "ate_m", "hz"})
    ASSERT_TRUE(run[key].is_number()) << key << ": " << run.dump();
  // A 24-scan urban drive (~45 m) registered by cfear3.
  std::printf("cli odometry: drift %.3f %%, ATE %.3f m, RPE mean %.3f %% worst %.4f m\n",
              run["trans_err_pct"].get<double>(), run["ate_m"].get<double>(),
              run["rpe"]["trans_mean_pct"].get<double>(), run["rpe"]["trans_max_m"].get<double>());
  EXPECT_LT(run["trans_err_pct"].get<double>(), kDriftBoundPct);
  EXPECT_LT(run["ate_m"].get<double>(), kAteBoundM);
  // Per-pair relative pose error, for sequences too short for KITTI drift.
  const auto& rpe = run["rpe"];
  ASSERT_TRUE(rpe.is_object()) << run.dump();
  EXPECT_EQ(rpe["pairs"], kFrames - 1);
  EXPECT_EQ(rpe["per_pair"].size(), static_cast<std::size_t>(kFrames - 1));
  EXPECT_LT(rpe["trans_mean_pct"].get<double>(), kRpeBoundPct);
  EXPECT_GE(rpe["trans_max_m"].get<double>(), rpe["trans_mean_m"].get<double>());
  for (const char* stage : {"detect", "points", "motion_comp", "surface", "registration", "total"})
    EXPECT_TRUE(run["stage_ms"][stage].is_number()) << stage;

  const fs::path seq = dir / "urban-seq";
  for (const char* file : {"est_tum.txt", "est_kitti.txt", "gt_tum.txt", "gt_kitti.txt"})
    EXPECT_EQ(count_lines(slurp(seq / file)), static_cast<std::size_t>(kFrames)) << file;
  const auto metrics = nlohmann::json::parse(slurp(seq / "metrics.json"));
  EXPECT_EQ(metrics["frames"], kFrames);
  EXPECT_TRUE(metrics["evaluation"].is_object());
  // The plot: a real PNG.
  const std::string png = slurp(seq / "trajectory.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  // bfar eval on the written files gives the same drift.
  const Result e = bfar("eval " + (seq / "est_tum.txt").string() + " " +
                        (seq / "gt_tum.txt").string() + " --lengths 10,20,30 --step 1 --json");
  ASSERT_EQ(e.status, 0) << e.err;
  const auto ej = nlohmann::json::parse(e.out);
  EXPECT_NEAR(ej["trans_err_pct"].get<double>(), run["trans_err_pct"].get<double>(), 1e-6);
  EXPECT_NEAR(ej["ate_m"].get<double>(), run["ate_m"].get<double>(), 1e-6);
}

TEST_F(CliOdometry, ResultsDoNotDependOnTheThreadCount) {
  // Half the drive: read-ahead and detection threads are busy from the
  // first scans on.
  std::string estimates[2];
  for (int t = 1; t <= 2; ++t) {
    const fs::path dir = out("threads" + std::to_string(t));
    const Result r = bfar("odometry " + sequence().string() + " --out " + dir.string() +
                          " --no-plot --quiet --frames 12 --threads " + std::to_string(t));
    ASSERT_EQ(r.status, 0) << r.err;
    estimates[t - 1] = slurp(dir / "urban-seq" / "est_tum.txt");
  }
  EXPECT_FALSE(estimates[0].empty());
  EXPECT_EQ(estimates[0], estimates[1]);
}

TEST_F(CliOdometry, HelpShowsTheDetectorTheRunUses) {
  const Result r = bfar("odometry --help");
  ASSERT_EQ(r.status, 0) << r.err;
  // cfear3, the default preset, detects with CFEAR's k-strongest filter.
  EXPECT_NE(r.out.find("cfear3: kstrongest k=40 z_min=60"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("--detector TEXT=bfar"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("--train INT=20"), std::string::npos) << r.out;
}

TEST_F(CliOdometry, DetectorOptionsReplaceThePresetsDetector) {
  const Result r = bfar("odometry " + sequence().string() +
                        " --detector bfar --train 10 --scale 1 --offset 20 --frames 8 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = nlohmann::json::parse(r.out)["runs"][0];
  EXPECT_EQ(run["detector"], "bfar");
  EXPECT_EQ(run["frames"], 8);
  EXPECT_TRUE(run["trans_err_pct"].is_null());  // 8 scans: shorter than any 100 m segment
}

// --grid-res, --resample, --keyframes and --cost replace the preset's r, f,
// s and cost (and only those), as the JSON's odometry_config says.
TEST_F(CliOdometry, PresetOverridesReachTheRun) {
  const auto preset = short_run(""), denser = short_run(" --resample 2"),
             other = short_run(" --grid-res 2.5 --keyframes 2 --cost p2l"),
             keyframes = short_run(" --keyframe-resample 3");
  const auto config = [](const nlohmann::json& j) { return j["odometry_config"].get<std::string>(); };
  EXPECT_NE(config(preset).find("r=3 f=1 s=4 cost=p2p"), std::string::npos) << config(preset);
  EXPECT_NE(config(denser).find("r=3 f=2 s=4 cost=p2p"), std::string::npos) << config(denser);
  EXPECT_NE(config(other).find("r=2.5 f=1 s=2 cost=p2l"), std::string::npos) << config(other);
  EXPECT_NE(config(other).find("association=2.5 m"), std::string::npos) << config(other);
  EXPECT_NE(config(denser).find("kstrongest k=40 z_min=60"), std::string::npos);  // the preset's detector
  EXPECT_NE(config(keyframes).find("r=3 f=1 keyframe_f=3 s=4"), std::string::npos)
      << config(keyframes);
  // They ran: a different estimate each, still a good one.
  const auto rpe = [](const nlohmann::json& j) { return j["rpe"]["trans_mean_pct"].get<double>(); };
  EXPECT_NE(rpe(denser), rpe(preset));
  EXPECT_NE(rpe(other), rpe(preset));
  EXPECT_NE(rpe(keyframes), rpe(preset));
  EXPECT_LT(rpe(keyframes), kRpeBoundPct);
  EXPECT_LT(rpe(denser), kRpeBoundPct);
}

// --resolution replaces the dataset preset's bin size (Oxford: 0.0438 m, its
// SDK's 0.0432): at half the size every range is half as long, and so is the
// estimated motion.
TEST_F(CliOdometry, ResolutionReplacesThePresetsBinSize) {
  const auto rpe_pct = [&](const std::string& extra) {
    const nlohmann::json run = short_run(extra);
    return run.is_null() ? -1.0 : run["rpe"]["trans_mean_pct"].get<double>();
  };
  const double preset = rpe_pct(""), same = rpe_pct(" --format oxford --resolution 0.0438"),
               half = rpe_pct(" --resolution 0.0219");
  EXPECT_EQ(same, preset);  // the simulator writes the preset's bin size
  EXPECT_LT(preset, kRpeBoundPct);
  EXPECT_GT(half, 40.0);
  EXPECT_LT(half, 60.0);
}

// --every N: a lower frame rate on the same sequence (scans 0, N, 2N, ...
// of those --frames keeps), still evaluated per pair against the composed
// ground truth.
TEST_F(CliOdometry, EveryNthScanIsALowerFrameRate) {
  const Result r = bfar("odometry " + sequence().string() + " --frames 12 --every 3 --threads 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto run = nlohmann::json::parse(r.out)["runs"][0];
  EXPECT_EQ(run["frames"], 4);
  EXPECT_EQ(run["rpe"]["pairs"], 3);
  EXPECT_LT(run["rpe"]["trans_mean_pct"].get<double>(), kRpeBoundPct);
  // Each pair spans three scans' motion.
  const Result every = bfar("odometry " + sequence().string() + " --frames 12 --threads 1 --json");
  ASSERT_EQ(every.status, 0) << every.err;
  const auto one = nlohmann::json::parse(every.out)["runs"][0]["rpe"]["per_pair"];
  const double three = one[0]["motion_m"].get<double>() + one[1]["motion_m"].get<double>() +
                       one[2]["motion_m"].get<double>();
  EXPECT_NEAR(run["rpe"]["per_pair"][0]["motion_m"].get<double>(), three, 0.02 * three);
  // --start: the same stride from scan 1 (scans 1, 4, 7, 10).
  const Result later = bfar("odometry " + sequence().string() + " --frames 12 --start 1 --every 3 --threads 1 --json");
  ASSERT_EQ(later.status, 0) << later.err;
  const auto shifted = nlohmann::json::parse(later.out)["runs"][0];
  EXPECT_EQ(shifted["frames"], 4);
  const double from_one = one[1]["motion_m"].get<double>() + one[2]["motion_m"].get<double>() +
                          one[3]["motion_m"].get<double>();
  EXPECT_NEAR(shifted["rpe"]["per_pair"][0]["motion_m"].get<double>(), from_one, 0.02 * from_one);
}

TEST_F(CliOdometry, BadInputIsOneClearLine) {
  const Result missing = bfar("odometry " + (scratch_root() / "nowhere").string() + " --json");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
  EXPECT_EQ(count_lines(missing.err), 1u) << missing.err;
  EXPECT_TRUE(missing.out.empty());

  const Result preset = bfar("odometry " + sequence().string() + " --preset cfear9");
  EXPECT_NE(preset.status, 0);
  EXPECT_NE(preset.err.find("cfear9"), std::string::npos) << preset.err;

  const Result resolution = bfar("odometry " + sequence().string() + " --resolution -1");
  EXPECT_NE(resolution.status, 0);
  EXPECT_NE(resolution.err.find("--resolution"), std::string::npos) << resolution.err;
  EXPECT_EQ(count_lines(resolution.err), 1u) << resolution.err;

  for (const char* bad : {"--resample 0.5", "--keyframe-resample 0.5", "--keyframes 0",
                          "--grid-res -3", "--cost p3p"}) {
    const Result r = bfar("odometry " + sequence().string() + " " + bad + " --json");
    EXPECT_NE(r.status, 0) << bad;
    const std::string flag = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_TRUE(r.out.empty()) << bad;
  }

  const Result format = bfar("odometry " + sequence().string() + " --format sonar");
  EXPECT_NE(format.status, 0);
  EXPECT_NE(format.err.find("--format"), std::string::npos) << format.err;

  const Result step = bfar("odometry " + sequence().string() + " --step 0");
  EXPECT_NE(step.status, 0);
  EXPECT_NE(step.err.find("--step"), std::string::npos) << step.err;

  for (const auto& [args, option] :
       {std::pair{sequence().string() + " --every 0", "--every"},
        std::pair{std::string("--every 2"), "--every"},
        std::pair{sequence().string() + " --start 24", "--start"},
        std::pair{sequence().string() + " --frames 8 --start 8", "--start"},
        std::pair{std::string("--start 1"), "--start"}}) {
    const Result r = bfar("odometry " + args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.err.find(option), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
  }
}

}  // namespace
