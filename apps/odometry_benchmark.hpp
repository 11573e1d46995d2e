// The built-in odometry benchmark of `bfar odometry` (no PATH): simulated
// sequences, cached on disk, and the detectors it compares.
//
// Sequences: urban, highway and open (tunnel with --scenarios), each at least
// kBenchmarkLengthM long, seed 1, written once by the simulator into the
// cache folder (BFAR_CACHE_DIR, else $XDG_CACHE_HOME/bfar, else
// ~/.cache/bfar) under a name that encodes everything it depends on, so a
// changed simulator or length never reuses a stale folder. The simulator
// writes atomically, so a folder that exists is complete.
//
// Detectors (all through the one detector API, raw uint8 counts unless said):
//   bfar-paper   BFAR, CA, 10 + 2 cells per side (N = 20 training cells),
//                a = 1, b = 20: the paper's learned parameters, with Z the
//                window mean of the raw counts (see README: the paper's
//                Pfa_ub column is the sum convention, its a and b act on the
//                mean)
//   bfar-best    the best (a, b) of a small sweep, learned on the first
//                scenario only and evaluated on all (the paper's protocol)
//   kstrongest   the preset's CFEAR filter (cfear3: k = 40, z_min = 60)
//   cfar-1e-2,   CA-CFAR, 20 + 2 per side, in the power domain (where its
//   cfar-1e-4    Pfa is exact for exponential speckle), at two Pfa
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bfar/io/dataset_preset.hpp"
#include "bfar/core/detector_config.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/sim/scenario.hpp"

namespace bfar::cli {

inline constexpr double kBenchmarkLengthM = 500.0;

struct NamedDetector {
  std::string name;         ///< "bfar-paper", "kstrongest", "cfar-1e-2", ...
  DetectorConfig config;
  std::string description;  ///< parameters, for tables and metrics.json
};

/// The odometry preset `preset` (cfear1|cfear2|cfear3) with the dataset
/// variant of `format`. The readers already apply the dataset's sweep
/// direction (io/dataset_preset.hpp), so the odometry must not mirror the
/// angles again: reverse_sweep is off. Throws ConfigError for an unknown preset.
odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format);

/// The cache root (see the file comment); created if missing.
std::filesystem::path benchmark_cache_dir();

/// The cached sequence folder of `scenario` (simulated on first use with
/// `threads` workers; `quiet` suppresses the progress line).
std::filesystem::path benchmark_sequence(const std::filesystem::path& cache, sim::Scenario scenario,
                                         int threads, bool quiet);

NamedDetector paper_bfar();
/// BFAR with CA over 10 + 2 per side, a and b as given (named "bfar-a<A>-b<B>").
NamedDetector bfar_with(double a, double b);
/// The sweep bfar-best is chosen from.
std::vector<NamedDetector> bfar_sweep();
NamedDetector kstrongest_of(const DetectorConfig& preset_detector);
NamedDetector cfar_at(double pfa);

}  // namespace bfar::cli
