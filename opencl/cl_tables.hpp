// The host-built lookup tables that make every uint8 test on the device an
// integer comparison (see kernels/detect_u8.cl), and the per-window-size OS
// ranks and TM trims, laid out for the device. Their entries come from
// core/estimator_tables.hpp, the tables the CPU backends use too, so the
// device reproduces the oracle exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "bfar/core/detector_config.hpp"

namespace bfar::opencl {

/// Kernel modes of detect_u8 (and the estimator codes), matching the .cl sources.
enum class U8Mode : int { limit = 0, os = 1, tm = 2, level = 3, kstrongest = 4 };

struct U8Tables {
  U8Mode mode = U8Mode::level;
  /// limit[m * 256 + x]: number of exact window sums U of m cells (U in
  /// [0, fixed[255] * m]) with threshold_of(U * 2^-f / m) < value[x]; T is
  /// nondecreasing in U, so detection <=> U < limit. Rows m that the
  /// estimator cannot use are left 0.
  std::vector<std::uint64_t> limit;
  std::vector<std::int32_t> q;      ///< OS: max{y : T(value[y]) < value[x]}, or -1
  std::vector<std::int32_t> per_n;  ///< [2n] OS rank / TM trim_lo, [2n+1] TM trim_hi
  int level = 256;  ///< fixed: smallest x with value > b; kstrongest: smallest x with value >= z_min
};

U8Tables build_u8_tables(const DetectorConfig& config);

/// per_n as above, for the float path as well.
std::vector<std::int32_t> per_window_size(const DetectorConfig& config);

}  // namespace bfar::opencl
