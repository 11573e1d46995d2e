// The machine description of a benchmark run: what a reader needs to judge
// its figures (CPU, caches, backends, compiler and flags, date).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bfar::bench {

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

}  // namespace bfar::bench
