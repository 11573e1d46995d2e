// The benchmark input: deterministic Navtech-like uint8 scans with the
// statistics of real Oxford scans, and the statistics themselves.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bfar/core/scan.hpp"

namespace bfar::bench {

/// Size of the reference scan: Oxford Radar RobotCar (Navtech CTS350-X).
inline constexpr std::size_t kAzimuths = 400;
inline constexpr std::size_t kBins = 3768;

/// A deterministic Navtech-like uint8 scan: exponential speckle over a noise
/// floor that falls with range and varies with azimuth, a bright near-range
/// housing return, building walls (thick returns spanning many azimuths with a
/// decaying tail behind them), extended returns (vegetation, parked cars) and
/// point targets; log-compressed at 0.5 dB per count (count = 20 log10 power,
/// rounded, clipped to 0..255). At the reference size its statistics are close
/// to real Oxford scans (docs/architecture.md, *The simulator's radar model*):
/// mean 11.6 (real: 11.5), 35 % zeros, 99th percentile 71 (real: 73-76),
/// standard deviation 16.8 (real: 15), nothing saturated (max 107). Deterministic: the same seed gives the same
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

}  // namespace bfar::bench
