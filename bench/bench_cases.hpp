// Benchmark cases of bfar (DESIGN.md §7), shared by `bfar bench` and the
// plain Google Benchmark binary `bfar_benchmarks`.
//
// Every figure is a ratio to two peers measured in the same run, on the same
// inputs, compiled with the same flags:
//   naive     the per-cell window loop of the public CFEAR/BFAR code: for every
//             cell, loop over its training cells, sum (OS: std::nth_element on
//             a copy of the window), compare;
//   roofline  the memory floor: memcpy of the scan's bytes in and of a
//             mask-sized buffer out.
// Inputs are realistic Navtech-like scans (make_navtech_scan) built before the
// timed loops and rotated: a pool of distinct scans larger than the last-level
// cache, one scan (or one batch) per iteration, so they are not cache-resident.
//
//   bfar::bench::BenchOptions options;        // every supported backend, every case
//   bfar::bench::Report report = bfar::bench::run(options);
//   for (const auto& r : report.results) ...  // median of 5 repetitions
//
// Contract: the library never prints (BenchOptions::progress is the caller's
// stream). run() and Suite's constructor throw ConfigError for an unknown case
// (listing the valid ones) or a bad thread count, and BackendError for a
// backend that is unknown or not supported here. Google Benchmark keeps a
// process-wide registry: run() clears it before and after, so call run() from
// one thread at a time and not while other benchmarks are registered.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/core/detections.hpp"
#include "bfar/core/detector_config.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::bench {

// ---------------------------------------------------------------- inputs

/// Size of the reference scan: Oxford Radar RobotCar (Navtech CTS350-X).
inline constexpr std::size_t kAzimuths = 400;
inline constexpr std::size_t kBins = 3768;

/// A deterministic Navtech-like uint8 scan: exponential speckle over a noise
/// floor that falls with range and varies with azimuth, a bright near-range
/// housing return, building walls (thick returns spanning many azimuths with a
/// decaying tail behind them), extended returns (vegetation, parked cars) and
/// point targets; log-compressed at 0.5 dB per count (count = 20 log10 power,
/// rounded, clipped to 0..255). At the reference size its statistics are close
/// to real Oxford scans (DESIGN.md §4): mean 11.6 (real: 11.5), 35 % zeros,
/// 99th percentile 71 (real: 73-76), standard deviation 16.8 (real: 15),
/// nothing saturated (max 107). Deterministic: the same seed gives the same
/// scan (the random numbers are platform-independent; the math functions are
/// the C library's).
ScanU8 make_navtech_scan(std::uint64_t seed, std::size_t azimuths = kAzimuths,
                         std::size_t bins = kBins);

struct ScanStats {
  double mean = 0.0;
  double stddev = 0.0;
  double zero_fraction = 0.0;
  int p99 = 0;  ///< 99th percentile (smallest value with >= 99 % of cells at or below it)
  int max = 0;
};
ScanStats scan_stats(const ScanViewU8& scan);

/// Bytes of the largest data or unified cache (sysfs), 0 if unknown.
std::size_t last_level_cache_bytes();

/// Default bytes of each rotated input pool: max(64 MiB, 1.5 x the last-level
/// cache), at most 4 GiB and a quarter of the available memory.
std::size_t default_pool_bytes();

// ----------------------------------------------------------------- cases

enum class InputType { u8, f32 };
std::string_view to_string(InputType input) noexcept;  ///< "uint8", "float32"

struct Case {
  std::string name;
  std::string description;
  DetectorConfig config;
  InputType input = InputType::u8;
  std::size_t scans_per_iteration = 1;  ///< > 1: a BatchDetector batch per iteration
  std::string naive_case;               ///< the case whose naive peer this one is compared with
};

/// ca-train20, ca-train10, os-train20, ca-train20-float32, ca-train20-batch16:
/// 400 x 3768 scans, BFAR (a = 1, b = 20, raw domain), 2 guard cells per side.
const std::vector<Case>& all_cases();
/// Throws ConfigError ("case = <name>: unknown benchmark case; valid: ...").
const Case& find_case(std::string_view name);
/// "ca-train20, ca-train10, ..."
std::string case_names();

/// What every benchmarked detector writes: the detection list and the byte mask
/// (the roofline copies a mask out too).
inline constexpr OutputRequest kBenchRequest{true, false, false};

// ----------------------------------------------------------------- peers

/// The naive peer: for every cell, a loop over its training cells (the same
/// window, truncation and minimum-cell rules as the library), then T = a Z + b
/// and x > T. CA sums in integers (uint8) or in double left to right (float32)
/// and takes the mean as the reference kernels do, so on the same input its
/// detections equal the scalar backend's; OS copies the window and calls
/// std::nth_element. Implements bfar and cfar with the ca and os estimators in
/// the raw domain; anything else is a ConfigError. Fills points and the mask.
class NaiveDetector {
 public:
  explicit NaiveDetector(const DetectorConfig& config);
  void detect(const ScanViewU8& scan, Detections& out);
  void detect(const ScanViewF32& scan, Detections& out);

 private:
  template <class T>
  void run(const ScanView<T>& scan, std::vector<T>& window, Detections& out) const;
  DetectorConfig config_;
  std::vector<std::uint8_t> window_u8_;
  std::vector<float> window_f32_;
};

/// The roofline peer: copies `scan_bytes` bytes from the scan into a buffer
/// and a `mask_bytes` buffer out.
class Roofline {
 public:
  Roofline(std::size_t scan_bytes, std::size_t mask_bytes);
  void run(const void* scan);

 private:
  std::vector<unsigned char> in_, mask_, mask_out_;
};

// ---------------------------------------------------------- the runner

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
  std::ostream* progress = nullptr;  ///< a line per finished benchmark, if set
};

/// One measured (case, backend, threads). Times are the median of the
/// repetitions, real (wall-clock) time, per scan.
struct Result {
  std::string case_name, backend;
  int threads = 1;
  double ms_per_scan = 0.0;
  double gcells_per_s = 0.0;
  double roofline_ratio = 0.0;          ///< ms_per_scan / roofline ms_per_scan (lower is better)
  double speedup_vs_naive = 0.0;        ///< naive ms_per_scan (single thread) / ms_per_scan
  double detections_per_scan = 0.0;     ///< on the first scan of the pool
  std::size_t mismatches_vs_naive = 0;  ///< mask cells that differ from the naive peer there
  /// CPU time of the calling thread per scan (median). For single-thread rows
  /// well below ms_per_scan, the machine was busy: rerun on an idle one.
  double cpu_ms_per_scan = 0.0;
};

/// A peer's own figures: "naive" (per case) or "roofline" (per input type).
struct Peer {
  std::string peer;       ///< "naive" or "roofline"
  std::string case_name;  ///< naive: the case; roofline: empty
  InputType input = InputType::u8;
  double ms_per_scan = 0.0;
  double gcells_per_s = 0.0;
  double detections_per_scan = 0.0;  ///< naive only
  double cpu_ms_per_scan = 0.0;
};

struct CacheInfo {
  int level = 0;
  std::string type;  ///< "Data", "Instruction", "Unified"
  std::size_t bytes = 0;
  int shared_by = 0;  ///< logical CPUs sharing it
};

struct Machine {
  std::string cpu_model;  ///< /proc/cpuinfo "model name"
  int logical_cpus = 0;
  int physical_cores = 0;     ///< distinct (physical id, core id) pairs; 0 if unknown
  int threads_available = 0;  ///< resolve_thread_count(0)
  double mhz = 0.0;           ///< Google Benchmark's estimate
  bool cpu_scaling = false;   ///< frequency scaling enabled (timings may be noisier)
  std::vector<CacheInfo> caches;
  std::vector<std::string> compiled_backends, supported_backends;
  std::string compiler;  ///< e.g. "GCC 12.2.0"
  std::string build;     ///< build type and flags where the build passed them in
  std::string date_utc;  ///< ISO 8601
};
Machine describe_machine();

/// How the run was made: what a reader needs to reproduce it.
struct Setup {
  int repetitions = 0;
  double min_time_s = 0.0;
  std::string aggregate = "median";
  std::size_t azimuths = kAzimuths, bins = kBins;
  std::size_t pool_bytes = 0;
  std::size_t pool_scans_u8 = 0, pool_scans_f32 = 0;  ///< 0 when no case used that input
  std::size_t llc_bytes = 0;
  ScanStats input;  ///< statistics of the first pool scan
};

struct Report {
  Machine machine;
  Setup setup;
  std::vector<Result> results;  ///< case order, then backend order, then threads
  std::vector<Peer> peers;
  /// Largest wall-clock / CPU time ratio over the single-thread rows and the
  /// peers: about 1 on an idle machine; above ~1.2 other work was competing.
  double contention = 1.0;
};

/// Registers the benchmarks of `options`, runs them through Google Benchmark
/// with a capturing reporter (nothing is printed), and returns the medians.
Report run(const BenchOptions& options);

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
