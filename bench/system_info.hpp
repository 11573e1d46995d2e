// What Linux says about this machine (/proc/cpuinfo, /proc/meminfo and the
// sysfs cache folders): the benchmark sizes its input pools from it and the
// machine description reports it. Anything unreadable is reported as unknown
// (0 or empty), never as an error: a benchmark still runs without it.
#pragma once

#include <cstddef>
#include <string>

namespace bfar::bench {

/// Bytes of the largest data or unified cache (sysfs), 0 if unknown.
std::size_t last_level_cache_bytes();

/// MemAvailable of /proc/meminfo in bytes, 0 if unknown.
std::size_t available_memory_bytes();

struct CpuInfo {
  std::string model;       ///< the first "model name"
  int physical_cores = 0;  ///< distinct (physical id, core id) pairs; 0 if unknown
};
/// From /proc/cpuinfo.
CpuInfo read_cpu_info();

}  // namespace bfar::bench
