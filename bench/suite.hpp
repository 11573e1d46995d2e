// The benchmark suite: the Google Benchmark benchmarks of a set of cases and
// backends, with the rotated input pools they run on and their detectors.
//
// Contract: the Suite's constructor throws ConfigError for an unknown case
// (listing the valid ones), a bad thread count, repetition count or time, and
// BackendError for a backend that is unknown or not supported here.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "bfar/bench/cases.hpp"
#include "bfar/bench/input_scans.hpp"

namespace bfar::bench {

/// Default bytes of each rotated input pool: max(64 MiB, 1.5 x the last-level
/// cache), at most 4 GiB and a quarter of the available memory.
std::size_t default_pool_bytes();

struct BenchOptions {
  std::vector<std::string> backends;  ///< empty: every compiled backend supported here
  std::vector<std::string> cases;     ///< empty: every case
  /// Thread counts of the batch cases (0: BFAR_THREADS or all cores);
  /// empty: 1 and all. Duplicates are dropped.
  std::vector<int> batch_threads;
  int repetitions = 5;         ///< the median is reported; 0: Google Benchmark's flag
  double min_time_s = 0.2;     ///< per repetition; 0: Google Benchmark's flag
  double warmup_s = 0.0;       ///< Google Benchmark warm-up before the first repetition (0: none;
                               ///< every detector already ran once on the pool, untimed)
  std::size_t pool_bytes = 0;  ///< per input type; 0: default_pool_bytes()
  /// A folder of recorded uint8 scans of kAzimuths x kBins (any format
  /// io::read_any_scan reads, e.g. an Oxford `radar/` folder) to build the
  /// pools from instead of the simulated ones (input_scans.hpp): the speed of a
  /// path can depend on the data (how many cells a screen leaves undecided,
  /// how they cluster). Empty: simulated.
  std::string input_dir;
  std::ostream* progress = nullptr;  ///< a line per finished benchmark, if set
};

/// How the run was made: what a reader needs to reproduce it.
struct Setup {
  int repetitions = 0;
  double min_time_s = 0.0;
  std::string aggregate = "median";
  std::size_t azimuths = kAzimuths, bins = kBins;
  std::size_t pool_bytes = 0;
  std::size_t pool_scans_u8 = 0, pool_scans_f32 = 0;  ///< 0 when no case used that input
  std::size_t llc_bytes = 0;
  std::string input_source = "simulated";  ///< or the folder of recorded scans
  std::size_t base_scans = 0;              ///< distinct scans the pools rotate
  ScanStats input;  ///< statistics of the first pool scan
};

/// The benchmarks of a set of cases and backends, with their inputs and
/// detectors; benchmarks_main.cpp registers them for Google Benchmark's own
/// main. Everything expensive (input pools, detectors, the naive reference
/// masks) is built on first use, outside the timed loops.
class Suite {
 public:
  enum class Kind { backend, naive, roofline };
  /// One registered benchmark.
  struct Info {
    std::string name;  ///< "<case>/<backend>", "<case>/<backend>/threads:<n>",
                       ///< "<case>/naive", "roofline/<uint8|float32>"
    Kind kind = Kind::backend;
    std::string case_name;  ///< empty for roofline
    std::string backend;    ///< "naive" / "roofline" for the peers
    InputType input = InputType::u8;
    int threads = 1;
    std::size_t scans_per_iteration = 1;
    std::size_t cells_per_scan = kAzimuths * kBins;
  };

  /// Resolves and validates the options (throws as run() does); registers nothing.
  explicit Suite(const BenchOptions& options);
  ~Suite();
  Suite(const Suite&) = delete;
  Suite& operator=(const Suite&) = delete;

  /// Registers one Google Benchmark per entry; the Suite must outlive the run.
  /// Repetitions, min time and warm-up are set from the options where non-zero
  /// (zero leaves them to Google Benchmark's command-line flags). All run in
  /// real time, in milliseconds, with counters cells/s, scans/s, bytes/s and
  /// detections/scan.
  void register_benchmarks();

  const std::vector<Info>& entries() const noexcept { return infos_; }
  /// Detections per scan and mask mismatches with the naive peer, for entry
  /// `index`, once it has run (0 before).
  double detections_per_scan(std::size_t index) const;
  std::size_t mismatches_vs_naive(std::size_t index) const;
  /// The setup (pool sizes are filled in once the pools exist).
  Setup setup() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::vector<Info> infos_;
};

}  // namespace bfar::bench
