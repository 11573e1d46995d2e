// Several sequence runs (sequence_run.hpp) on one budget of worker threads:
// what `bfar odometry` and the benchmark protocol run.
//
//   std::vector<bfar::eval::BatchRun> runs = ...;  // sequence + options each
//   bfar::eval::run_batch(runs, 0);                // results in runs[i].result
//
// With several runs, up to `threads` of them go at once, each single-threaded
// (whole runs in parallel scale better than detection ahead of one
// registration); a single run gets all the workers for detection ahead of its
// registration. The runs are deterministic, so the results do not depend on
// the thread count.
//
// Errors: ConfigError for a run without a sequence (field "sequence") or an
// invalid thread count (core/threads.hpp), before any work; otherwise what
// run_sequence throws. `progress` callbacks of different runs are called
// concurrently.
#pragma once

#include <span>

#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"

namespace bfar::eval {

struct BatchRun {
  const io::Sequence* sequence = nullptr;  ///< not owned; outlives run_batch
  RunOptions options;  ///< as run_sequence takes them; run_batch sets `threads`
  RunResult result;    ///< filled by run_batch
};

/// Runs every run of `runs`; `threads`: 0 = BFAR_THREADS or all cores.
void run_batch(std::span<BatchRun> runs, int threads);

}  // namespace bfar::eval
