// The built-in simulated sequences of `bfar odometry` (no PATH, the
// benchmark protocol of eval/benchmark_protocol.hpp) and `bfar experiments`,
// cached on disk.
//
// Sequences: urban, highway and open (tunnel with --scenarios), each at least
// kBenchmarkLengthM long, seed 1, written once by the simulator into the
// cache folder (BFAR_CACHE_DIR, else $XDG_CACHE_HOME/bfar, else
// ~/.cache/bfar) under a name that encodes everything it depends on, so a
// changed simulator or length never reuses a stale folder. The simulator
// writes atomically, so a folder that exists is complete.
//
// Errors: IoError naming the folder that cannot be created or written.
#pragma once

#include <filesystem>

#include "bfar/sim/scenario.hpp"

namespace bfar::cli {

inline constexpr double kBenchmarkLengthM = 500.0;

/// The cache root (see the file comment); created if missing.
std::filesystem::path benchmark_cache_dir();

/// The cached sequence folder of `scenario`, at least `length_m` long
/// (simulated on first use with `threads` workers; `quiet` suppresses the
/// progress line).
std::filesystem::path benchmark_sequence(const std::filesystem::path& cache, sim::Scenario scenario,
                                         int threads, bool quiet,
                                         double length_m = kBenchmarkLengthM);

}  // namespace bfar::cli
