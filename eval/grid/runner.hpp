// Running a grid on one machine: resume from the result file, then the
// remaining jobs in parallel with oneTBB, each job single-threaded.
//
//   bfar::eval::GridStore store(out / "grid.csv");
//   bfar::eval::GridRunOptions options;
//   options.threads = 2;
//   const auto outcome = bfar::eval::run_grid(grid, store, options);
//   outcome.rows;      // one per job, in job order (computed now or reused)
//   outcome.jobs_run;  // what this call computed
//
// Resume (plan_grid): a stored row whose key (a, b, sequence) is a job's is
// reused when its fingerprint equals the job's; a stored row with a job's
// key and another fingerprint was computed with another configuration (other
// odometry parameters, window, frames, evaluation settings, or another
// sequence of the same name) and is an error — one output folder holds one
// experiment; pass `restart` (bfar grid --restart) to discard the file's
// rows, or use another folder. Stored rows of keys that are not jobs of this
// grid (a grid that was larger, other sequences) are kept in the file
// untouched and are not reported.
//
// Scheduling: `threads` workers (0 = oneTBB's default concurrency, at most
// the number of pending jobs) in a oneTBB task_arena pull the pending jobs
// from one queue, longest sequences first so the last jobs to start are the
// short ones. Each finished job is put into the store at once (the file is
// rewritten atomically), so an interrupted run loses only the jobs in
// progress. Results do not depend on `threads` (run_sequence is
// deterministic).
//
// Errors: plan_grid throws IoError(store path, ...) for a row of another
// configuration (above). run_grid throws ConfigError("threads", ...) for more
// than 1024 threads, and the first exception a job threw (as thrown by
// Grid::run); workers then take no new job, the jobs in progress finish
// and are stored, and the call rethrows. Threads: `progress` is called from
// the workers (concurrently: it must be thread-safe), with the number of
// scans just processed.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/store.hpp"

namespace bfar::eval {

/// What is stored and what is left to run.
struct GridPlan {
  std::vector<std::optional<GridRow>> stored;  ///< per job: the reused row, if any
  std::vector<std::size_t> pending;            ///< jobs to run, in the order they start
  std::size_t pending_scans = 0;               ///< scans of the pending jobs
};

struct GridRunOptions {
  std::size_t threads = 0;  ///< workers; 0 = all cores
  /// Discard the stored rows (the file is rewritten empty) instead of resuming.
  bool restart = false;
  /// Called with units of scans processed (thread-safe, see above).
  std::function<void(std::size_t scans)> progress;
  /// Called once (on MPI: on rank 0) after resuming and before any job, with
  /// what is stored and what is left (e.g. to size a progress bar).
  std::function<void(const GridPlan& plan)> on_plan;
};

/// Compares the store with the grid's jobs (see Resume above). Pending jobs
/// are ordered longest sequence first, then by job index.
GridPlan plan_grid(const Grid& grid, const GridStore& store);

struct GridOutcome {
  std::vector<GridRow> rows;      ///< one per job, in job order (empty on MPI worker ranks)
  std::size_t jobs_total = 0;     ///< jobs of the grid
  /// Jobs computed by this call: all ranks together on the root, the rank's
  /// own on MPI worker ranks.
  std::size_t jobs_run = 0;
  std::size_t workers = 0;        ///< jobs run at the same time
  double wall_s = 0.0;            ///< wall time of the computation
  bool root = true;               ///< false on MPI worker ranks
};

/// plan_grid (after clearing the store if `restart`), then the pending jobs
/// on `threads` workers.
GridOutcome run_grid(const Grid& grid, GridStore& store, const GridRunOptions& options = {});

/// The shared job queue of the runners: hands out plan.pending in order,
/// until exhausted or stopped. Thread-safe.
class GridQueue {
 public:
  explicit GridQueue(const std::vector<std::size_t>& pending) : pending_(pending) {}
  /// The next job, or nullopt when none is left or stop() was called.
  std::optional<std::size_t> next() noexcept {
    if (stopped_.load(std::memory_order_acquire)) return std::nullopt;
    const std::size_t k = next_.fetch_add(1, std::memory_order_relaxed);
    if (k >= pending_.size()) return std::nullopt;
    return pending_[k];
  }
  void stop() noexcept { stopped_.store(true, std::memory_order_release); }
  bool stopped() const noexcept { return stopped_.load(std::memory_order_acquire); }

 private:
  const std::vector<std::size_t>& pending_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stopped_{false};
};

/// Fills `outcome.rows` from the plan's stored rows and the computed ones
/// (`computed[j]` set for each job run); the reported rows carry this grid's
/// pfa_ub. Shared by the runners.
void assemble_rows(const Grid& grid, const GridPlan& plan,
                   std::vector<std::optional<GridRow>>& computed, GridOutcome& outcome);

}  // namespace bfar::eval
