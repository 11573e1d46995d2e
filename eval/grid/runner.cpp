#include "bfar/eval/grid/runner.hpp"

#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>

#include "bfar/core/error.hpp"

namespace bfar::eval {

GridPlan plan_grid(const Grid& grid, const GridStore& store) {
  GridPlan plan;
  plan.stored.resize(grid.jobs());
  for (std::size_t j = 0; j < grid.jobs(); ++j) {
    const GridRow key = grid.key_row(j);
    std::optional<GridRow> row = store.find(key);
    if (!row) {
      plan.pending.push_back(j);
      continue;
    }
    if (row->fingerprint != key.fingerprint)
      throw IoError(store.path().string(),
                    "holds a result for a = " + number_text(key.a) + ", b = " +
                        number_text(key.b) + " on " + key.sequence +
                        " computed with another configuration (fingerprint " + row->fingerprint +
                        ", this grid " + key.fingerprint +
                        "); use another output folder, or restart to discard the stored rows");
    plan.stored[j] = std::move(row);
  }
  // Longest sequences first (stable: then by job index), so the short jobs
  // fill the gaps at the end.
  std::stable_sort(plan.pending.begin(), plan.pending.end(), [&](std::size_t x, std::size_t y) {
    return grid.frames(grid.job(x).sequence) > grid.frames(grid.job(y).sequence);
  });
  for (std::size_t j : plan.pending) plan.pending_scans += grid.frames(grid.job(j).sequence);
  return plan;
}

void assemble_rows(const Grid& grid, const GridPlan& plan,
                   std::vector<std::optional<GridRow>>& computed, GridOutcome& outcome) {
  outcome.rows.clear();
  outcome.rows.reserve(grid.jobs());
  for (std::size_t j = 0; j < grid.jobs(); ++j) {
    GridRow row = computed[j] ? std::move(*computed[j]) : *plan.stored[j];
    row.pfa_ub = grid.key_row(j).pfa_ub;  // a stored row may come from an a-grid
    outcome.rows.push_back(std::move(row));
  }
}

GridOutcome run_grid(const Grid& grid, GridStore& store, const GridRunOptions& options) {
  if (options.threads > 1024)
    throw ConfigError("threads", std::to_string(options.threads), "must be in [0, 1024]");
  if (options.restart) store.clear();
  const GridPlan plan = plan_grid(grid, store);
  if (options.on_plan) options.on_plan(plan);
  const auto start = std::chrono::steady_clock::now();

  GridOutcome outcome;
  outcome.jobs_total = grid.jobs();
  const std::size_t threads =
      options.threads == 0 ? static_cast<std::size_t>(tbb::info::default_concurrency())
                           : options.threads;
  outcome.workers = std::max<std::size_t>(1, std::min(threads, plan.pending.size()));

  std::vector<std::optional<GridRow>> computed(grid.jobs());
  GridQueue queue(plan.pending);
  std::mutex error_mutex;
  std::exception_ptr error;
  std::atomic<std::size_t> jobs_run{0};
  const std::function<void()> on_scan = [&] {
    if (options.progress) options.progress(1);
  };
  // Each worker pulls jobs until the queue is empty or a job failed.
  const auto worker = [&] {
    while (const auto job = queue.next()) {
      try {
        GridRow row = grid.run(*job, on_scan);
        store.put(row);
        computed[*job] = std::move(row);
        jobs_run.fetch_add(1, std::memory_order_relaxed);
      } catch (...) {
        queue.stop();
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  if (!plan.pending.empty()) {
    tbb::task_arena arena(static_cast<int>(outcome.workers));
    arena.execute([&] {
      tbb::task_group group;
      for (std::size_t w = 0; w < outcome.workers; ++w) group.run(worker);
      group.wait();
    });
  }
  if (error) std::rethrow_exception(error);

  outcome.jobs_run = jobs_run.load();
  outcome.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  assemble_rows(grid, plan, computed, outcome);
  return outcome;
}

}  // namespace bfar::eval
