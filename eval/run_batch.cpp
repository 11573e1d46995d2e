#include "bfar/eval/run_batch.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "bfar/core/error.hpp"
#include "bfar/core/threads.hpp"

namespace bfar::eval {

void run_batch(std::span<BatchRun> runs, int threads) {
  for (const BatchRun& run : runs)
    if (run.sequence == nullptr) throw ConfigError("sequence", "null", "a run needs a sequence");
  const int workers = resolve_thread_count(threads);
  const auto one = [](BatchRun& run, std::size_t inner_threads) {
    RunOptions options = run.options;
    options.threads = inner_threads;
    run.result = run_sequence(*run.sequence, options);
  };
  if (runs.size() == 1) {
    one(runs[0], static_cast<std::size_t>(workers));
    return;
  }
  tbb::task_arena arena(workers);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t i) { one(runs[i], 1); });
  });
}

}  // namespace bfar::eval
