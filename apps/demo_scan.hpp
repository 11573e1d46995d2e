// The built-in scan of `bfar demo`: a spinning-radar-like polar scan whose
// noise model is known exactly, so measured false-alarm and detection rates
// can be set against the closed forms of threshold_math.hpp.
#pragma once

#include <cstdint>
#include <vector>

#include "bfar/core/scan.hpp"

namespace bfar::cli {

struct DemoTarget {
  std::size_t azimuth = 0;
  std::size_t bin = 0;
  double snr = 0.0;  ///< linear, Swerling I
};

struct DemoScan {
  /// Navtech counts 20*log10(power) (0.5 dB per count), unquantised: in the
  /// power domain the detector sees the exact exponential samples.
  ScanF32 counts;
  /// The same scan as the sensor stores it: rounded, clipped to 0..255.
  ScanU8 counts_u8;
  /// Mean noise power of every cell (azimuths * bins).
  std::vector<double> noise_power;
  std::vector<DemoTarget> targets;
};

/// 400 azimuths x 3768 bins at 0.0438 m. The noise floor falls with range
/// (from 30 dB to 13 dB of power, e-folding over 1000 bins) and varies by
/// +-2 dB with azimuth; speckle is exponential (square-law detector); each
/// azimuth holds one point target of SNR 8..25 dB away from the range ends.
DemoScan make_demo_scan(std::uint64_t seed);

}  // namespace bfar::cli
