// bfar_benchmarks: the plain Google Benchmark binary over the cases of
// bench.hpp — every case x every supported backend (batch cases with
// 1 thread and with all threads), plus the naive and roofline peers as their
// own benchmarks. Google Benchmark's flags all work, e.g.
//
//   bfar_benchmarks --benchmark_filter='ca-train20/'
//       --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//       --benchmark_format=json          (one command line)
//
// Repetitions and min time are left to those flags (Google Benchmark's
// defaults: one repetition of at least 0.5 s). Benchmark names:
// <case>/<backend>, <case>/<backend>/threads:<n>, <case>/naive,
// roofline/uint8, roofline/float32. Inputs are built the first time a
// benchmark that needs them runs, outside its timed loop; with
// BFAR_BENCH_INPUT=DIR they are built from the recorded scans in DIR
// (BenchOptions::input_dir), e.g. the real Oxford clip's radar/ folder.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "bfar/bench/bench.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  try {
    bfar::bench::BenchOptions options;  // every case, every supported backend
    options.repetitions = 0;            // from --benchmark_repetitions
    options.min_time_s = 0.0;           // from --benchmark_min_time
    options.warmup_s = 0.0;             // from --benchmark_min_warmup_time
    if (const char* dir = std::getenv("BFAR_BENCH_INPUT")) options.input_dir = dir;
    bfar::bench::Suite suite(options);
    suite.register_benchmarks();
    benchmark::AddCustomContext("bfar_input", options.input_dir.empty() ? "simulated" : options.input_dir);
    benchmark::AddCustomContext("bfar_supported_backends", [] {
      std::string names;
      for (const auto& b : bfar::bench::describe_machine().supported_backends)
        names += (names.empty() ? "" : ",") + b;
      return names;
    }());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const std::exception& e) {
    std::cerr << "bfar_benchmarks: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
