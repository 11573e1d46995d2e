// The benchmark cases: which detector runs on which input, and which naive
// peer it is compared with.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/core/detections.hpp"
#include "bfar/core/detector_config.hpp"

namespace bfar::bench {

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
/// 400 x 3768 scans, BFAR (a = 1, b = 20, raw domain), 2 guard cells per side;
/// then what odometry users run on the same scans: bfar-paper (CA 10 + 2,
/// amplitude, a = 1, b = 20), cfar-power (CA 20 + 2, power, Pfa 1e-4) and
/// kstrongest (k = 40, z_min = 60).
const std::vector<Case>& all_cases();
/// Throws ConfigError ("case = <name>: unknown benchmark case; valid: ...").
const Case& find_case(std::string_view name);
/// "ca-train20, ca-train10, ..."
std::string case_names();

/// What every benchmarked detector writes: the detection list and the byte mask
/// (the roofline copies a mask out too).
inline constexpr OutputRequest kBenchRequest{true, false, false};

}  // namespace bfar::bench
