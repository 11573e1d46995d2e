// The benchmark input: consecutive scans of the project's simulated urban
// sequence, whose statistics are held to the real Oxford clip's by
// tests/sim/real_fidelity_test.cpp, and the statistics themselves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bfar/core/scan.hpp"

namespace bfar::bench {

/// Size of the benchmark's scans: Oxford Radar RobotCar (Navtech CTS350-X),
/// the simulator's default radar.
inline constexpr std::size_t kAzimuths = 400;
inline constexpr std::size_t kBins = 3768;

/// The seed of the simulated sequence the benchmark reads.
inline constexpr std::uint64_t kInputSeed = 20240607;

/// Scans 0..count-1 of the simulated urban sequence of `seed` (bfar::sim,
/// default radar: 400 x 3768): the simulator's radar model, calibrated on the
/// real Oxford clip (README, *The simulator*; for these scans
/// tests/bench/input_scans_test.cpp: count statistics within 15 %, every
/// uint8 case's detections per scan within 3.2x, measured 0.33-1.66x), so the
/// exact kernels, whose cost is the cells near a threshold, take about the real
/// scans' time (bench/README.md). Deterministic: the same seed
/// gives the same scans (the simulator is platform-independent up to the C
/// library's math functions). Rendered on the calling thread, about 30 ms a scan.
std::vector<ScanU8> simulated_scans(std::size_t count, std::uint64_t seed = kInputSeed);

struct ScanStats {
  double mean = 0.0;
  double stddev = 0.0;
  double zero_fraction = 0.0;
  int p99 = 0;  ///< 99th percentile (smallest value with >= 99 % of cells at or below it)
  int max = 0;
};
ScanStats scan_stats(const ScanViewU8& scan);

}  // namespace bfar::bench
