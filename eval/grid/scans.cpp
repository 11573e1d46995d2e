#include "bfar/eval/grid/scans.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <chrono>
#include <string>

#include "bfar/eval/run_recorder.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/features.hpp"
#include "bfar/odometry/odometry.hpp"

namespace bfar::eval {

const std::vector<io::SequenceScan>& GridScans::scans() const {
  // call_once: a throwing decode leaves the flag unset, so a later call retries.
  std::call_once(once_, [this] {
    std::vector<io::SequenceScan> decoded(end_);
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(std::size_t{0}, end_,
                        [&](std::size_t i) { decoded[i] = sequence_.read(i); });
    });
    scans_ = std::move(decoded);
  });
  return scans_;
}

// The same bookkeeping as run_sequence (run_recorder.hpp), over cached scans.
RunResult run_on_scans(const io::Sequence& sequence, const std::vector<io::SequenceScan>& scans,
                       const RunOptions& options, const std::function<void()>& on_scan) {
  odometry::validate(options.odometry);
  validate(options.evaluation);
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  r.sequence = sequence.root().filename().string();
  odometry::FeatureExtractor extractor(options.odometry.features);
  odometry::Odometry odometry(options.odometry);
  odometry::FrameFeatures features;
  RunRecorder recorder(sequence, r);
  const std::size_t rows = scans.empty() ? 0 : scans.front().scan.azimuths;
  const std::size_t bins = scans.empty() ? 0 : scans.front().scan.bins;
  for (const io::SequenceScan& scan : scans) {
    if (scan.scan.azimuths != rows || scan.scan.bins != bins)
      throw IoError(scan.path.string(), "has " + std::to_string(scan.scan.azimuths) + " x " +
                                            std::to_string(scan.scan.bins) +
                                            " cells, the first scan " + std::to_string(rows) +
                                            " x " + std::to_string(bins));
    extractor.extract(scan.scan.view(), scan.stamp_us, features);
    recorder.record(scan, odometry.process(features));
    if (on_scan) on_scan();
  }
  recorder.finish(options.evaluation);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace bfar::eval
