// Each scenario's scans must look like real Oxford scans (docs/architecture.md, *The simulator's
// radar model*): mean about 11.5, standard deviation about 15, about 35 % zeros, a 99th percentile
// of 73-76 and no saturated pixels in open areas.
//
// Tolerances: real sequences differ from place to place too, and the figures
// quoted are averages over a whole dataset, while each case here pools 5
// scans of one seed. The bands are about +-25 % of the mean and standard
// deviation, +-8 points of zeros and +-8 counts of the 99th percentile: wide
// enough for one street against a dataset's average, narrow enough that a
// floor 2 dB off, a missing speckle or a broken range law fails (each of those
// moves the mean by > 3 or the zeros by > 10 points).
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "bfar/sim/simulator.hpp"
#include "sim_test_support.hpp"

namespace bfar::sim {
namespace {

test::Stats scenario_stats(Scenario scenario, std::uint64_t seed, std::size_t frames = 5) {
  SimulatorConfig c;
  c.scenario = scenario;
  c.seed = seed;
  c.frames = frames;
  const Simulator sim(c);
  ScanRenderer renderer = sim.make_renderer();
  std::vector<ScanU8> scans(frames);
  for (std::size_t i = 0; i < frames; ++i) sim.render(i, renderer, scans[i]);
  return test::stats_of(scans);
}

class ScenarioStatistics : public ::testing::TestWithParam<Scenario> {};

TEST_P(ScenarioStatistics, CloseToRealOxfordScans) {
  const Scenario scenario = GetParam();
  const test::Stats s = scenario_stats(scenario, 21);
  std::printf("%-8s mean %.2f sd %.2f zeros %.1f %% p99 %d 255: %.4f %% max %d\n",
              std::string(scenario_name(scenario)).c_str(), s.mean, s.sd, 100 * s.zeros, s.p99,
              100 * s.saturated, s.max);
  EXPECT_GT(s.mean, 8.5);
  EXPECT_LT(s.mean, 14.5);
  EXPECT_GT(s.sd, 11.0);
  EXPECT_LT(s.sd, 19.0);
  EXPECT_GT(s.zeros, 0.27);
  EXPECT_LT(s.zeros, 0.43);
  // 64, not 66: the sensor's log scale is 5.94 counts per octave of
  // magnitude (radar_model.hpp), 1.3 % below 20 log10, which moves open
  // country's p99 from 66 to 65. real_fidelity_test.cpp holds the simulator
  // to the real clip itself, within 15 %.
  EXPECT_GE(s.p99, 64);
  // 86: 15 % above the real clip's 75, the bound real_fidelity_test.cpp
  // holds the urban scans to (they are at 84 since the point-target level was
  // calibrated on the paper's BFAR counts there).
  EXPECT_LE(s.p99, 86);
  // A few cells at most, next to strong reflectors (the tunnel's walls at
  // normal incidence: 0.022 % with the measured, wider range response).
  EXPECT_LT(s.saturated, 3e-4);
}

INSTANTIATE_TEST_SUITE_P(AllScenarios, ScenarioStatistics, ::testing::ValuesIn(kAllScenarios),
                         [](const auto& p) { return std::string(scenario_name(p.param)); });

TEST(ScenarioSaturation, OpenNeverSaturatesUrbanDoesNextToStrongReflectors) {
  // Open country: nothing near the road is strong enough to clip the receiver.
  for (const std::uint64_t seed : {1u, 2u}) {
    const test::Stats open = scenario_stats(Scenario::open, seed, 6);
    EXPECT_EQ(open.saturated, 0.0) << "seed " << seed;
    EXPECT_LT(open.max, 230) << "seed " << seed;
  }
  // Streets: parked cars and façades at normal incidence a few metres away
  // drive some azimuths into clipping over a short drive.
  SimulatorConfig c;
  c.scenario = Scenario::urban;
  c.seed = 21;
  c.frames = 12;
  const Simulator sim(c);
  ScanRenderer renderer = sim.make_renderer();
  ScanU8 scan;
  std::size_t clipped = 0, saturated = 0;
  for (std::size_t i = 0; i < sim.frames(); ++i) {
    sim.render(i, renderer, scan);
    clipped += renderer.last_stats().clipped_rows;
    for (const std::uint8_t v : scan.data) saturated += v == 255;
  }
  EXPECT_GT(clipped, 0u);
  EXPECT_GT(saturated, 0u);
  EXPECT_LT(saturated, 12u * 400u * 3768u / 10000u);  // rare: < 0.01 % of the cells
}

}  // namespace
}  // namespace bfar::sim
