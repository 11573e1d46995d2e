// The detectors the odometry benchmark protocol (benchmark_protocol.hpp)
// compares, each with the name and description its tables print.
//
// All act on uint8 scans through the one detector API, each in the domain
// it names:
//   bfar-paper   BFAR, CA, 10 + 2 cells per side (N = 20 training cells),
//                a = 1, b = 20: the paper's learned parameters, with Z the
//                window mean in the amplitude domain (GridSpec::paper_window;
//                see README: the paper's Pfa_ub column is the sum convention,
//                its a and b act on the mean)
//   bfar-a<A>-b<B>  the same window with other (a, b): the sweep bfar-best
//                is learned from (bfar_sweep)
//   kstrongest   the preset's CFEAR filter on the raw counts (cfear3: k = 40,
//                z_min = 60)
//   cfar-1e-2,   CA-CFAR, 20 + 2 per side, in the power domain (where its
//   cfar-1e-4    Pfa is exact for exponential speckle), at two Pfa
//
// Errors: ConfigError from DetectorConfig validation (bfar_with, cfar_at).
#pragma once

#include <string>
#include <vector>

#include "bfar/core/detector_config.hpp"

namespace bfar::eval {

struct NamedDetector {
  std::string name;         ///< "bfar-paper", "kstrongest", "cfar-1e-2", ...
  DetectorConfig config;
  std::string description;  ///< parameters, for tables and metrics.json
};

NamedDetector paper_bfar();
/// BFAR with CA over 10 + 2 per side, a and b as given (named "bfar-a<A>-b<B>").
NamedDetector bfar_with(double a, double b);
/// The sweep bfar-best is chosen from: a = 0.5, 1, 2 x b = 10, 20, 30 (a-major).
std::vector<NamedDetector> bfar_sweep();
NamedDetector kstrongest_of(const DetectorConfig& preset_detector);
NamedDetector cfar_at(double pfa);

}  // namespace bfar::eval
