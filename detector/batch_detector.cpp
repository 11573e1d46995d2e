#include "bfar/detector/batch_detector.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <limits>
#include <string>
#include <type_traits>

#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar {
namespace {

constexpr std::size_t kNoScan = std::numeric_limits<std::size_t>::max();

/// Splits scans into `bounds.size() - 1` contiguous runs of about equal work:
/// run r is [bounds[r], bounds[r + 1]). Work is counted in cells, plus one per
/// scan so that empty scans count too. Depends only on the scans' sizes, so a
/// batch always maps to the same runs (and Detectors).
template <class T>
void split_into_runs(std::span<const ScanView<T>> scans, std::vector<std::size_t>& bounds) {
  const std::size_t runs = bounds.size() - 1;
  std::size_t total = 0;
  for (const auto& s : scans) total += s.azimuths * s.bins + 1;
  std::size_t next = 1, done = 0;
  bounds[0] = 0;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    done += scans[i].azimuths * scans[i].bins + 1;
    // Run `next` starts after the scan that reaches next/runs of the work.
    while (next < runs && done * runs >= total * next) bounds[next++] = i + 1;
  }
  while (next <= runs) bounds[next++] = scans.size();
}

/// Concurrency of the arena: `threads`, but no more than oneTBB's process-wide
/// limit. Asking for more workers than that limit only makes oneTBB print a
/// warning on stderr (a library must not print) and gains nothing; the runs
/// (and so the results) stay one per thread either way.
int arena_concurrency(int threads) {
  const std::size_t limit =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(limit, 1)));
}

/// Rethrows `error` as the same bfar exception class with "scan <i>: " in front
/// of its message. Exceptions that are not bfar::Error propagate unchanged.
[[noreturn]] void rethrow_for_scan(const std::exception_ptr& error, std::size_t scan) {
  const std::string prefix = "scan " + std::to_string(scan) + ": ";
  try {
    std::rethrow_exception(error);
  } catch (const ConfigError& e) {
    throw ConfigError(prefix + e.field(), e.value(), e.reason());
  } catch (const IoError& e) {
    throw IoError(prefix + e.path(), e.problem());
  } catch (const InputError& e) {
    throw InputError(prefix + e.what());
  } catch (const BackendError& e) {
    throw BackendError(prefix + e.what());
  } catch (const Error& e) {
    throw Error(prefix + e.what());
  }
}

}  // namespace

struct BatchDetector::Impl {
  /// The first failure of one run: the scan and what it threw.
  struct Failure {
    std::size_t scan = kNoScan;
    std::exception_ptr error;
  };

  Impl(const DetectorConfig& config, const Backend& backend, const OutputRequest& request,
       int requested_threads)
      : threads(resolve_thread_count(requested_threads)),
        bounds(static_cast<std::size_t>(threads) + 1),
        failures(static_cast<std::size_t>(threads)),
        arena(arena_concurrency(threads)) {
    // A device backend takes the whole batch in one call of one kernel
    // (Kernel::run_batch: one launch over all scans); its own queue keeps
    // the device busy, so CPU threads would only compete for it.
    device = backend.batches_on_device();
    const int count = device ? 1 : threads;
    detectors.reserve(static_cast<std::size_t>(count));
    for (int t = 0; t < count; ++t) detectors.emplace_back(config, backend, request);
    // Creates the arena now rather than inside the first detect().
    arena.initialize();
  }

  template <class T>
  void detect(std::span<const ScanView<T>> scans, std::vector<Detections>& outs) {
    outs.resize(scans.size());
    if (device) {
      detect_on_device(scans, outs);
      return;
    }
    split_into_runs(scans, bounds);
    std::fill(failures.begin(), failures.end(), Failure{});
    first_failure.store(kNoScan, std::memory_order_relaxed);
    // One run per Detector, each processed in order by its own Detector; the
    // static partitioner hands the runs out evenly, without work stealing.
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, detectors.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& runs) {
            for (std::size_t r = runs.begin(); r != runs.end(); ++r) process_run(r, scans, outs);
          },
          tbb::static_partitioner());
    });
    rethrow_first_failure();
  }

  /// The device path: every view checked in order (so the lowest failing
  /// scan is the one reported, as on the CPU path), then one run_batch.
  template <class T>
  void detect_on_device(std::span<const ScanView<T>> scans, std::vector<Detections>& outs) {
    for (std::size_t i = 0; i < scans.size(); ++i) {
      try {
        validate_view(scans[i]);
        if constexpr (std::is_same_v<T, float>) check_finite(scans[i]);
      } catch (...) {
        rethrow_for_scan(std::current_exception(), i);
      }
    }
    Detector& d = detectors.front();
    d.kernel().run_batch(scans, d.request(), std::span<Detections>(outs));
  }

  /// Runs the scans of run `r`, stopping at its first failure, or as soon as a
  /// lower-indexed scan is known to have failed (its error wins anyway).
  template <class T>
  void process_run(std::size_t r, std::span<const ScanView<T>> scans,
                   std::vector<Detections>& outs) {
    for (std::size_t i = bounds[r]; i < bounds[r + 1]; ++i) {
      if (i > first_failure.load(std::memory_order_relaxed)) return;
      try {
        detectors[r].detect(scans[i], outs[i]);
      } catch (...) {
        failures[r] = Failure{i, std::current_exception()};
        std::size_t known = first_failure.load(std::memory_order_relaxed);
        while (i < known && !first_failure.compare_exchange_weak(known, i)) {
        }
        return;
      }
    }
  }

  /// Runs are contiguous and stop at their first failure, so the smallest
  /// failing index over the runs is the batch's first failing scan: the error
  /// reported does not depend on the thread count or on timing.
  void rethrow_first_failure() const {
    const Failure* first = nullptr;
    for (const Failure& f : failures)
      if (f.scan != kNoScan && (first == nullptr || f.scan < first->scan)) first = &f;
    if (first != nullptr) rethrow_for_scan(first->error, first->scan);
  }

  int threads;
  bool device = false;              ///< one run_batch per batch, no thread split
  std::vector<Detector> detectors;  ///< one per run (one on a device)
  std::vector<std::size_t> bounds;  ///< threads + 1 run boundaries
  std::vector<Failure> failures;    ///< one per run
  std::atomic<std::size_t> first_failure{kNoScan};
  tbb::task_arena arena;
};

BatchDetector::BatchDetector(const DetectorConfig& config, const OutputRequest& request,
                             int threads)
    : BatchDetector(config, active_backend(), request, threads) {}

BatchDetector::BatchDetector(const DetectorConfig& config, std::string_view backend,
                             const OutputRequest& request, int threads)
    : BatchDetector(config, find_backend(backend), request, threads) {}

BatchDetector::BatchDetector(const DetectorConfig& config, const Backend& backend,
                             const OutputRequest& request, int threads)
    : impl_(std::make_unique<Impl>(config, backend, request, threads)) {}

BatchDetector::~BatchDetector() = default;
BatchDetector::BatchDetector(BatchDetector&&) noexcept = default;
BatchDetector& BatchDetector::operator=(BatchDetector&&) noexcept = default;

void BatchDetector::detect(std::span<const ScanViewU8> scans, std::vector<Detections>& outs) {
  impl_->detect(scans, outs);
}

void BatchDetector::detect(std::span<const ScanViewF32> scans, std::vector<Detections>& outs) {
  impl_->detect(scans, outs);
}

int BatchDetector::threads() const noexcept { return impl_->threads; }
const Backend& BatchDetector::backend() const noexcept {
  return impl_->detectors.front().backend();
}
const DetectorConfig& BatchDetector::config() const noexcept {
  return impl_->detectors.front().config();
}
const OutputRequest& BatchDetector::request() const noexcept {
  return impl_->detectors.front().request();
}

}  // namespace bfar
