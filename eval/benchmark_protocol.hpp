// The odometry benchmark protocol of `bfar odometry` without PATH (the
// paper's protocol): learn BFAR's (a, b) on one sequence, evaluate on all.
//
//   bfar::eval::BenchmarkConfig config;
//   config.odometry = preset;                          // every run's parameters
//   config.fixed = {paper_bfar(), kstrongest_of(preset.detector), cfar_at(1e-2)};
//   config.sweep = bfar_sweep();                       // benchmark_detectors.hpp
//   const auto result = bfar::eval::run_benchmark({{"urban", &urban}, {"open", &open}}, config);
//   result.learned[1];  // the (a, b) learned on urban, run on open
//
// Phase 1: every fixed detector on every sequence, and every sweep detector
// on the training sequence (the first) only, all at once on config.threads
// workers (run_batch.hpp). The learned detector is the sweep's best there
// (best_sweep_run). Phase 2: the learned detector on the other sequences; on
// the training sequence its sweep run is reused. Each run is one detector on
// one sequence with config.odometry, its detector replaced by the run's.
// Deterministic: the results do not depend on the thread count.
//
// Errors: ConfigError before any work for no sequences ("sequences"), a null
// sequence ("sequence"), an empty sweep ("sweep"), or an odometry config that
// a detector makes invalid (odometry::validate); otherwise what run_sequence
// throws. `on_scan` is called concurrently from the worker threads.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bfar/eval/benchmark_detectors.hpp"
#include "bfar/eval/evaluation.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::eval {

struct BenchmarkSequence {
  std::string name;                        ///< for tables ("urban")
  const io::Sequence* sequence = nullptr;  ///< not owned
};

struct BenchmarkConfig {
  odometry::OdometryConfig odometry;  ///< every run's, with the run's detector
  std::vector<NamedDetector> fixed;   ///< run on every sequence
  std::vector<NamedDetector> sweep;   ///< the candidates, run on the first sequence
  std::string learned_name = "bfar-best";
  std::optional<std::size_t> frames;  ///< only the first N scans of each sequence
  bool skip_bad = false;              ///< skip unreadable scans (RunOptions::skip_bad)
  EvaluationConfig evaluation;
  int threads = 0;                    ///< 0 = BFAR_THREADS or all cores
  std::function<void()> on_scan;      ///< after every scan of every run
};

/// One detector on one sequence.
struct DetectorRun {
  std::string sequence;  ///< BenchmarkSequence::name
  NamedDetector detector;
  RunResult result;
};

struct BenchmarkResult {
  std::vector<std::vector<DetectorRun>> fixed;  ///< [sequence][config.fixed index]
  std::vector<DetectorRun> sweep;               ///< on the first sequence, config.sweep order
  std::size_t best = 0;                         ///< the learned one: index into sweep
  /// [sequence]: sweep[best]'s detector, named config.learned_name, its
  /// description followed by " (learned on <first sequence>)".
  std::vector<DetectorRun> learned;
};

/// The index of the best run: the smallest translation drift, then rotation
/// drift, then ATE (a sequence shorter than the shortest drift segment only
/// has ATE); a missing value counts as infinite, ties go to the first.
/// Throws ConfigError ("sweep") when `runs` is empty.
std::size_t best_sweep_run(const std::vector<DetectorRun>& runs);

/// The scans run_benchmark processes in all (for a progress bar).
std::size_t benchmark_scans(const std::vector<BenchmarkSequence>& sequences,
                            const BenchmarkConfig& config);

BenchmarkResult run_benchmark(const std::vector<BenchmarkSequence>& sequences,
                              const BenchmarkConfig& config);

}  // namespace bfar::eval
