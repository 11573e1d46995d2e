// bfar_odometry_benchmarks: CFEAR-style odometry throughput on Oxford-size
// scans, single-threaded (docs/architecture.md, *Performance*, "scans per second single-threaded
// for a fixed configuration, with the stage breakdown"). Google Benchmark's flags all work, e.g.
//
//   bfar_odometry_benchmarks --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true --benchmark_format=json
//
// Input: the first kFrames scans of the simulated urban sequence (seed 1,
// 400 x 3768 bins at 0.0438 m, the benchmark of `bfar odometry`), rendered in
// memory once, before any timed loop. One iteration runs a fresh Odometry
// over all of them (the first scan has nothing to register against, as in a
// real run), so items_per_second is scans per second. Counters, per scan:
// the stage breakdown in ms (detect, points, motion, surface, registration),
// the detection share of the total (%), detections and surface points, and
// the registration's work: rounds, solver iterations (Ceres' count) and
// correspondences of the final association.
//
// Cases (<preset>/<detector>): cfear3/kstrongest, cfear2/kstrongest,
// cfear1/kstrongest (each preset's own k-strongest filter), cfear3/
// bfar-paper (a = 1, b = 20 on the paper's window, eval::GridSpec), and
// cfear3-f2/kstrongest, cfear3-f3/kstrongest (cfear3 with the surface points
// sampled on a grid of side r / 2 and r / 3: `--resample`, what its lower
// per-pair error costs) and cfear3-kf2/kstrongest, cfear3-kf3/kstrongest (only
// the keyframes' points on the grid of r / 2 or r / 3: `--keyframe-resample`). The figures to compare are ratios between cases of
// one run (same machine, same scans): e.g. bfar-paper's scans/s over
// k-strongest's.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "bfar/eval/grid/spec.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/odometry.hpp"
#include "bfar/sim/simulator.hpp"

namespace {

constexpr std::size_t kFrames = 40;
// Scans 0 and 1: the first keyframe, and the start-up registration from an
// unknown velocity (several guesses, then the de-skew rounds; odometry.cpp).
constexpr std::size_t kStartupScans = 2;

struct Input {
  std::vector<bfar::ScanU8> scans;
  std::vector<std::int64_t> stamps;
};

/// The scans, rendered the first time a benchmark asks (outside its loop).
const Input& input() {
  static const Input in = [] {
    bfar::sim::SimulatorConfig config;  // urban, seed 1: the `bfar odometry` benchmark's
    config.frames = kFrames;
    const bfar::sim::Simulator sim(config);
    bfar::sim::ScanRenderer renderer = sim.make_renderer();
    Input made;
    made.scans.resize(sim.frames());
    for (std::size_t i = 0; i < sim.frames(); ++i) {
      sim.render(i, renderer, made.scans[i]);
      made.stamps.push_back(sim.stamp_us(i));
    }
    return made;
  }();
  return in;
}

void run_odometry(benchmark::State& state, const bfar::odometry::OdometryConfig& config) {
  const Input& in = input();
  bfar::odometry::StageTimings sum;
  double detections = 0.0, surface = 0.0, startup_ms = 0.0;
  double rounds = 0.0, solver_iterations = 0.0, correspondences = 0.0;
  std::size_t scans = 0;
  bfar::odometry::Odometry odometry(config);
  for (auto _ : state) {
    odometry.reset();
    for (std::size_t i = 0; i < in.scans.size(); ++i) {
      const bfar::odometry::OdometryStep step = odometry.process(in.scans[i].view(), in.stamps[i]);
      sum += step.timings;
      if (i < kStartupScans) startup_ms += step.timings.total_ms;
      detections += static_cast<double>(step.points);
      surface += static_cast<double>(step.surface_points);
      rounds += step.registration.rounds;
      solver_iterations += step.registration.iterations;
      correspondences += static_cast<double>(step.registration.correspondences);
      benchmark::DoNotOptimize(step.pose);
    }
    scans += in.scans.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(scans));
  const double n = static_cast<double>(scans);
  const bfar::odometry::StageTimings mean = sum / n;
  state.counters["detect_ms"] = mean.detect_ms;
  state.counters["points_ms"] = mean.points_ms;
  state.counters["motion_ms"] = mean.motion_comp_ms;
  state.counters["surface_ms"] = mean.surface_ms;
  state.counters["registration_ms"] = mean.registration_ms;
  state.counters["total_ms"] = mean.total_ms;
  state.counters["detect_share_pct"] = 100.0 * sum.detect_ms / sum.total_ms;
  const double runs = static_cast<double>(state.iterations());
  state.counters["startup_ms"] = startup_ms / runs;
  // Scans per second once started: the rate over a long sequence.
  state.counters["steady_scans_per_s"] =
      (n - runs * kStartupScans) / ((sum.total_ms - startup_ms) * 1e-3);
  state.counters["detections"] = detections / n;
  state.counters["surface_points"] = surface / n;
  state.counters["rounds"] = rounds / n;
  state.counters["solver_iterations"] = solver_iterations / n;
  state.counters["correspondences"] = correspondences / n;
}

void register_case(const std::string& name, const bfar::odometry::OdometryConfig& config) {
  benchmark::RegisterBenchmark(name.c_str(),
                               [config](benchmark::State& s) { run_odometry(s, config); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    for (const char* preset : {"cfear3", "cfear2", "cfear1"})
      register_case(std::string(preset) + "/kstrongest", bfar::odometry::preset(preset));
    bfar::odometry::OdometryConfig paper = bfar::odometry::preset("cfear3");
    paper.features.detector = bfar::eval::GridSpec::paper_window();
    paper.features.detector.scale = 1.0;
    paper.features.detector.offset = 20.0;
    register_case("cfear3/bfar-paper", paper);
    // cfear3 with the scans' sampling factor f, or only the keyframes' (kf).
    const auto cfear3_with = [](std::optional<double> f, std::optional<double> kf) {
      bfar::odometry::OdometryConfig c = bfar::odometry::preset("cfear3");
      bfar::odometry::PresetOverrides overrides;
      overrides.resample_factor = f;
      overrides.keyframe_resample_factor = kf;
      bfar::odometry::apply(overrides, c);
      return c;
    };
    register_case("cfear3-f2/kstrongest", cfear3_with(2.0, std::nullopt));
    register_case("cfear3-f3/kstrongest", cfear3_with(3.0, std::nullopt));
    register_case("cfear3-kf2/kstrongest", cfear3_with(std::nullopt, 2.0));
    register_case("cfear3-kf3/kstrongest", cfear3_with(std::nullopt, 3.0));
    benchmark::AddCustomContext("bfar_input", "simulated urban, seed 1, first " +
                                                  std::to_string(kFrames) +
                                                  " scans of 400 x 3768");
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const std::exception& e) {
    std::cerr << "bfar_odometry_benchmarks: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
