// Helpers shared by the grid tests: short simulated Oxford-format sequences
// (shared by every test process, simulated_sequences.hpp) and the small grid
// they all use.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "../apps/cli_runner.hpp"
#include "../simulated_sequences.hpp"
#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/spec.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::eval::test {

namespace fs = std::filesystem;

inline constexpr std::size_t kGridTestFrames = 16;

using ::bfar::test::test_root;

/// An urban sequence of kGridTestFrames scans for `seed`, named
/// "urban-seed<seed>", simulated on first use (simulated_sequences.hpp).
inline fs::path grid_test_sequence(std::uint64_t seed) {
  return ::bfar::test::cached_urban_sequence(seed, kGridTestFrames,
                                             "urban-seed" + std::to_string(seed));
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
