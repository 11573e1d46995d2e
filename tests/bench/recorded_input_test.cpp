// The benchmark's recorded input (BenchOptions::input_dir): the pools are the
// real Oxford clip's scans when asked (their statistics, not the simulated
// ones), and a folder that cannot serve is refused before anything runs,
// naming the file and what is wrong with it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../real_data.hpp"
#include "bfar/bench/suite.hpp"
#include "bfar/core/error.hpp"

namespace bfar::bench {
namespace {

namespace fs = std::filesystem;

BenchOptions one_case(const std::string& dir) {
  BenchOptions o;
  o.cases = {"ca-train10"};
  o.backends = {"scalar"};
  o.pool_bytes = 8u << 20;
  o.input_dir = dir;
  return o;
}

TEST(BenchRecordedInput, TheRealClipsScansMakeThePools) {
  const fs::path dir = test::real_clip(test::kOxfordClip);
  BFAR_SKIP_WITHOUT_CLIP(dir);
  const Suite suite(one_case((dir / "radar").string()));
  const bench::Setup s = suite.setup();
  EXPECT_EQ(s.input_source, (dir / "radar").string());
  EXPECT_EQ(s.base_scans, 6u);
  // The clip's first scan (../shared/data/real/README.md: whole-clip mean
  // about 11.9, 35 % zeros), not the simulated scans' statistics.
  EXPECT_NEAR(s.input.mean, 11.5, 0.5);
  EXPECT_NEAR(s.input.zero_fraction, 0.355, 0.02);
  const bench::Setup simulated = Suite(one_case("")).setup();
  EXPECT_EQ(simulated.input_source, "simulated");
  EXPECT_EQ(simulated.base_scans, 8u);
}

TEST(BenchRecordedInput, AFolderThatCannotServeIsRefused) {
  const fs::path root = fs::temp_directory_path() / "bfar_bench_recorded_input";
  fs::remove_all(root);
  fs::create_directories(root / "empty");
  try {
    Suite suite(one_case((root / "empty").string()));
    FAIL() << "an empty folder was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no scan files"), std::string::npos) << e.what();
  }
  const fs::path radiate = test::real_clip(test::kRadiateClip);
  if (fs::is_directory(radiate)) {  // 400 x 576 scans: not the cases' size
    try {
      Suite suite(one_case((radiate / "Navtech_Polar").string()));
      FAIL() << "RADIATE's 576-bin scans were accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("400 x 576"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace bfar::bench
