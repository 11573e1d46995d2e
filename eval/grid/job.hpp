// A grid search's jobs: every cell (a, b) of a GridSpec on every training
// sequence, each one odometry run (eval::run_sequence) and its evaluation.
//
//   bfar::eval::GridSetup setup;
//   setup.spec = spec;                                   // spec.hpp
//   setup.sequences.push_back({&sequence, bfar::odometry::preset("cfear3")});
//   setup.evaluation.drift.lengths_m = {100, 200, 400};
//   const bfar::eval::Grid grid(std::move(setup));
//   bfar::eval::GridRow row = grid.run(0);               // job 0, on this thread
//
// Jobs: job j is cell j / S on sequence j % S (S = sequences): the cells in
// grid_points() order, sequences inner. A job runs single-threaded, so jobs
// are what runs in parallel (runner.hpp, mpi.hpp). On a sequence
// whose decoded scans fit scan_cache_bytes, a job runs the odometry
// (FeatureExtractor then Odometry, scan by scan, exactly as run_sequence
// does with threads = 1) over the scans decoded once for all its jobs
// (scans.hpp); otherwise it is run_sequence with threads = 1 (its scans
// decoded on one helper thread). Both give the same numbers as a one-off
// run_sequence of the same options (tested), whatever the thread, process or
// order a job runs in, because the odometry is deterministic.
// A job's key is (a, b, sequence name); its fingerprint (fingerprint.hpp)
// covers the rest of its configuration.
//
// Errors: the constructor throws ConfigError for an invalid spec (field of
// validate(GridSpec)), no sequence ("sequences"), two sequences of the same
// folder name or a name with ',' or a line break ("sequence"), `frames` 0
// ("frames"), given scans of another length ("scans"), an invalid odometry
// or evaluation config; run() throws what
// run_sequence throws (IoError naming a scan file, ...), InputError for an
// index out of range. Threads: a Grid is immutable after construction; run()
// may be called from several threads at once. The Sequences must outlive it.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bfar/eval/evaluation.hpp"
#include "bfar/eval/grid/row.hpp"
#include "bfar/eval/grid/scans.hpp"
#include "bfar/eval/grid/spec.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::eval {

/// A training sequence and the odometry parameters used on it (their
/// detector is replaced by each cell's).
struct GridSequence {
  const io::Sequence* sequence = nullptr;  ///< not owned
  odometry::OdometryConfig odometry;
  /// Decoded scans to run on (e.g. shared with other runs of the caller);
  /// must hold the scans the grid runs (size() == frames). Null: the Grid
  /// decides with scan_cache_bytes.
  std::shared_ptr<const GridScans> scans;
};

struct GridSetup {
  GridSpec spec;
  std::vector<GridSequence> sequences;
  EvaluationConfig evaluation;
  /// Use only the first `frames` scans of each sequence (all: nullopt).
  std::optional<std::size_t> frames;
  /// Decoded scans kept in memory for the jobs (scans.hpp), sequence by
  /// sequence in setup order while they fit: each cached sequence is decoded
  /// once per process instead of once per job. 0 = stream every job from the
  /// files through run_sequence. Results are the same either way.
  std::size_t scan_cache_bytes = std::size_t{4} << 30;
};

/// Which cell on which sequence.
struct GridJob {
  std::size_t index = 0;
  std::size_t point = 0;     ///< into Grid::points()
  std::size_t sequence = 0;  ///< into setup().sequences
};

class Grid {
 public:
  explicit Grid(GridSetup setup);

  const GridSetup& setup() const noexcept { return setup_; }
  const GridSpec& spec() const noexcept { return setup_.spec; }
  const std::vector<GridPoint>& points() const noexcept { return points_; }
  std::size_t sequences() const noexcept { return setup_.sequences.size(); }
  std::size_t jobs() const noexcept { return points_.size() * sequences(); }
  GridJob job(std::size_t index) const;

  /// The sequence's folder name (the `sequence` column of the CSV).
  const std::string& sequence_name(std::size_t s) const { return names_.at(s); }
  /// The fingerprint of every job on sequence s, and its canonical text.
  const std::string& fingerprint(std::size_t s) const { return fingerprints_.at(s); }
  const std::string& fingerprint_text(std::size_t s) const { return fingerprint_texts_.at(s); }
  /// Scans a job on sequence s runs.
  std::size_t frames(std::size_t s) const { return ends_.at(s); }
  /// Whether jobs on sequence s use decoded scans kept in memory.
  bool cached(std::size_t s) const { return scans_.at(s) != nullptr; }

  /// The row a job would have: key and fingerprint, no metrics.
  GridRow key_row(std::size_t job) const;
  /// The exact options job `job` runs run_sequence with (tests compare a
  /// grid job with a one-off run through these).
  RunOptions run_options(std::size_t job) const;
  /// Runs job `job` on the calling thread; `on_scan` (if set) is called after
  /// each scan, on that thread.
  GridRow run(std::size_t job, const std::function<void()>& on_scan = {}) const;

 private:
  GridSetup setup_;
  std::vector<GridPoint> points_;
  std::vector<std::string> names_, fingerprints_, fingerprint_texts_;
  std::vector<std::size_t> ends_;
  std::vector<std::shared_ptr<const GridScans>> scans_;  ///< null: streamed
};

/// The row of a finished run_sequence of job `key` (its key and fingerprint
/// with the run's metrics; non-finite metrics become empty).
GridRow row_of(GridRow key, const RunResult& result);

}  // namespace bfar::eval
