// Helpers shared by the grid tests: short simulated Oxford-format sequences,
// written once per build under $BFAR_TEST_TMP/grid-sequences and reused by
// every test process (ctest runs each test in its own process), and the small
// grid they all use.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "../apps/cli_runner.hpp"
#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/spec.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/sim/sequence_writer.hpp"
#include "bfar/sim/simulator.hpp"

namespace bfar::eval::test {

namespace fs = std::filesystem;

inline constexpr std::size_t kGridTestFrames = 16;

inline fs::path test_root() {
  const char* root = std::getenv("BFAR_TEST_TMP");
  return root != nullptr && *root != '\0' ? fs::path(root)
                                          : fs::temp_directory_path() / "bfar-tests";
}

/// The cache key of a simulated sequence: a hash of every scan's stamp and
/// pose and of the first scan's cells, so that a change of the simulator
/// (its trajectories or its rendering) makes a new folder instead of reusing
/// the sequences an older build wrote.
inline std::string simulator_version_key(const sim::Simulator& simulator) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto add = [&](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<const unsigned char*>(p)[i]) * 0x100000001b3ull;
  };
  for (std::size_t i = 0; i < simulator.frames(); ++i) {
    const std::int64_t stamp = simulator.stamp_us(i);
    const io::Pose2 pose = simulator.pose(i);
    add(&stamp, sizeof stamp);
    add(&pose.x, sizeof pose.x);
    add(&pose.y, sizeof pose.y);
    add(&pose.yaw, sizeof pose.yaw);
  }
  sim::ScanRenderer renderer = simulator.make_renderer();
  ScanU8 scan;
  simulator.render(0, renderer, scan);
  add(scan.data.data(), scan.data.size());
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

/// An urban sequence of kGridTestFrames scans for `seed`, simulated on first
/// use and kept under its simulator_version_key. The writer is atomic: a
/// folder that exists is complete, and a concurrent writer of the same folder
/// losing the race is harmless.
inline fs::path grid_test_sequence(std::uint64_t seed) {
  sim::SimulatorConfig config;
  config.scenario = sim::Scenario::urban;
  config.seed = seed;
  config.frames = kGridTestFrames;
  const sim::Simulator simulator(config);
  const fs::path dir = test_root() / "grid-sequences" /
                       ("urban-seed" + std::to_string(seed) + "-" +
                        std::to_string(kGridTestFrames) + "-" + simulator_version_key(simulator));
  if (fs::is_directory(dir)) return dir;
  sim::WriteOptions options;
  options.threads = 2;
  try {
    sim::write_oxford_sequence(simulator, dir, options);
  } catch (const IoError&) {
    if (!fs::is_directory(dir)) throw;  // not a lost race
  }
  return dir;
}

/// The evaluation settings for 16-scan sequences (about 30 m of urban road).
inline EvaluationConfig short_evaluation() {
  EvaluationConfig e;
  e.drift.lengths_m = {10, 20};
  e.drift.step = 2;
  return e;
}

/// The odometry parameters of every grid test job: cfear3, the readers
/// already apply the dataset's sweep direction.
inline odometry::OdometryConfig test_odometry() {
  odometry::OdometryConfig c = odometry::preset("cfear3");
  c.features.reverse_sweep = false;
  return c;
}

/// A 2 x 2 grid: a = {0.5, 1}, b = {15, 25}, the paper's window.
inline GridSpec small_spec() {
  GridSpec spec;
  spec.a = {0.5, 1.0};
  spec.b = {15.0, 25.0};
  return spec;
}

inline GridSetup setup_for(const std::vector<const io::Sequence*>& sequences,
                           const GridSpec& spec = small_spec()) {
  GridSetup setup;
  setup.spec = spec;
  for (const io::Sequence* s : sequences) setup.sequences.push_back({s, test_odometry(), nullptr});
  setup.evaluation = short_evaluation();
  return setup;
}

/// A fresh directory per test (removed again when the test passes).
class GridScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = test_root() / (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    if (!HasFailure()) fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

using CommandResult = ::bfar::test::CliResult;

/// Polls `csv` (rewritten atomically after each job, so always whole) until
/// it holds at least `rows` rows, `run` has ended, or two minutes passed;
/// returns the rows it holds then.
inline std::size_t wait_for_rows(const fs::path& csv, std::size_t rows,
                                 const ::bfar::test::Background& run) {
  const auto count = [&] {
    const auto n = lines_of(read_text(csv)).size();
    return n > 0 ? n - 1 : 0;  // the header
  };
  for (int i = 0; i < 12000 && count() < rows && !::bfar::test::has_exited(run); ++i)
    ::usleep(10000);
  return count();
}

using ::bfar::test::run_command;

}  // namespace bfar::eval::test
