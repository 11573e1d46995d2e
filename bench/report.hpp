// bfar::bench::run(): the benchmarks of a set of options run through Google
// Benchmark, nothing printed, and the figures as ratios to the peers measured
// in the same run.
//
// Contract: the library never prints (BenchOptions::progress is the caller's
// stream). run() throws what Suite's constructor throws, and Error when a
// benchmark fails. Google Benchmark keeps a process-wide registry: run()
// clears it before and after, so call run() from one thread at a time and not
// while other benchmarks are registered.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "bfar/bench/cases.hpp"
#include "bfar/bench/machine.hpp"
#include "bfar/bench/suite.hpp"

namespace bfar::bench {

/// One measured (case, backend, threads). Times are the median of the
/// repetitions, real (wall-clock) time, per scan.
struct Result {
  std::string case_name, backend;
  int threads = 1;
  double ms_per_scan = 0.0;
  double gcells_per_s = 0.0;
  double roofline_ratio = 0.0;          ///< ms_per_scan / roofline ms_per_scan (lower is better)
  double speedup_vs_naive = 0.0;        ///< naive ms_per_scan (single thread) / ms_per_scan
  double detections_per_scan = 0.0;     ///< on the first scan of the pool
  std::size_t mismatches_vs_naive = 0;  ///< mask cells that differ from the naive peer there
  /// CPU time of the calling thread per scan (median). For single-thread rows
  /// well below ms_per_scan, the machine was busy: rerun on an idle one.
  double cpu_ms_per_scan = 0.0;
};

/// A peer's own figures: "naive" (per case) or "roofline" (per input type).
struct Peer {
  std::string peer;       ///< "naive" or "roofline"
  std::string case_name;  ///< naive: the case; roofline: empty
  InputType input = InputType::u8;
  double ms_per_scan = 0.0;
  double gcells_per_s = 0.0;
  double detections_per_scan = 0.0;  ///< naive only
  double cpu_ms_per_scan = 0.0;
};

struct Report {
  Machine machine;
  Setup setup;
  std::vector<Result> results;  ///< case order, then backend order, then threads
  std::vector<Peer> peers;
  /// Largest wall-clock / CPU time ratio over the single-thread rows and the
  /// peers: about 1 on an idle machine; above ~1.2 other work was competing.
  double contention = 1.0;
};

/// Registers the benchmarks of `options`, runs them through Google Benchmark
/// with a capturing reporter (nothing is printed), and returns the medians.
Report run(const BenchOptions& options);

}  // namespace bfar::bench
