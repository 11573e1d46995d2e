// BatchDetector: many scans at once, in parallel over scans on the CPU cores
// (oneTBB). small_gicp-style: the same config, backend and output request as
// Detector, one call for a whole batch.
//
//   bfar::BatchDetector batch(config);           // threads: BFAR_THREADS or all cores
//   std::vector<bfar::Detections> outs;          // reuse across batches
//   batch.detect(std::span(views), outs);        // outs[i] is the result of views[i]
//
// Contract:
// - Threads: at most threads() scans are processed at once, inside a private
//   tbb::task_arena (the calling thread takes part). The arena is capped at
//   oneTBB's process-wide limit when the BatchDetector is built (the cores
//   this process may use, unless a tbb::global_control lowers it), so asking
//   for more threads than that runs no more at once; results never depend
//   on it.
// - Determinism: outs[i] equals what Detector (same config, backend and
//   request) gives on scans[i], whatever the thread count and scheduling.
//   Scans are split into threads() contiguous runs of about equal cells, and
//   each run is processed in order by its own Detector, so which Detector
//   sees which scan depends only on the batch, never on timing.
// - Allocation: the constructor creates every Detector. detect() allocates
//   only to grow `outs` and the Detectors' scratch memory; once a batch of
//   the same scans (same count and sizes, in the same order) has run, it runs
//   again without calling operator new or malloc. oneTBB's task objects come
//   from its per-thread pools (tbbmalloc, never operator new); while several
//   threads really run at once those pools may take a few more blocks during
//   the first batches, then stop growing.
// - Exceptions: the constructors throw as Detector's (ConfigError for an
//   invalid config, BackendError for an unknown or unsupported backend) and
//   ConfigError for a bad thread count (resolve_thread_count). If scans fail
//   in detect() (InputError for an inconsistent view or a non-finite float
//   cell), the failure of the lowest-indexed failing scan is thrown, as the
//   same class, with what() reading "scan <i>: <original message>" (for
//   ConfigError and IoError the prefix is on field() / path()). Other
//   exception types (std::bad_alloc, ...) propagate unchanged. Scans after a
//   failure may or may not have been processed; outs[i] is then unspecified
//   for every i, but stays valid for reuse.
// - Device backends (opencl): the whole batch goes to one Kernel::run_batch
//   call (one launch over all scans' rows) of a single Detector instead of
//   the thread split; threads() is still what was asked, and results are the
//   same as Detector's scan by scan. Views are checked in order first, so the
//   error contract above holds unchanged.
// - Not thread-safe: one detect() at a time per BatchDetector.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "bfar/core/threads.hpp"
#include "bfar/detector/detector.hpp"

namespace bfar {

class BatchDetector {
 public:
  /// Uses active_backend(); `threads` goes through resolve_thread_count().
  explicit BatchDetector(const DetectorConfig& config, const OutputRequest& request = {},
                         int threads = 0);
  /// Uses the backend named `backend` (see find_backend()).
  BatchDetector(const DetectorConfig& config, std::string_view backend,
                const OutputRequest& request = {}, int threads = 0);
  BatchDetector(const DetectorConfig& config, const Backend& backend,
                const OutputRequest& request = {}, int threads = 0);
  ~BatchDetector();
  BatchDetector(BatchDetector&&) noexcept;
  BatchDetector& operator=(BatchDetector&&) noexcept;
  BatchDetector(const BatchDetector&) = delete;
  BatchDetector& operator=(const BatchDetector&) = delete;

  /// Detects scans[i] into outs[i] for every i, in parallel over scans.
  /// `outs` is resized to scans.size(); existing elements (and their
  /// buffers) are reused. See the file comment for the full contract.
  void detect(std::span<const ScanViewU8> scans, std::vector<Detections>& outs);
  void detect(std::span<const ScanViewF32> scans, std::vector<Detections>& outs);

  int threads() const noexcept;
  const Backend& backend() const noexcept;
  const DetectorConfig& config() const noexcept;
  const OutputRequest& request() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bfar
