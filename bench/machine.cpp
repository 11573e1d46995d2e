#include "bfar/bench/machine.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <thread>

#include "bfar/bench/system_info.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar::bench {

Machine describe_machine() {
  Machine m;
  const CpuInfo info = read_cpu_info();
  m.cpu_model = info.model;
  m.physical_cores = info.physical_cores;
  const benchmark::CPUInfo& cpu = benchmark::CPUInfo::Get();
  m.logical_cpus =
      cpu.num_cpus > 0 ? cpu.num_cpus : static_cast<int>(std::thread::hardware_concurrency());
  m.mhz = cpu.cycles_per_second / 1e6;
  m.cpu_scaling = cpu.scaling == benchmark::CPUInfo::ENABLED;
  for (const auto& c : cpu.caches)
    m.caches.push_back({c.level, c.type, static_cast<std::size_t>(c.size), c.num_sharing});
  try {
    m.threads_available = resolve_thread_count(0);
  } catch (const Error&) {
    m.threads_available = 0;  // a bad BFAR_THREADS is reported where it is used
  }
  for (const Backend* b : compiled_backends()) {
    m.compiled_backends.emplace_back(b->name());
    if (b->supported()) m.supported_backends.emplace_back(b->name());
  }
#if defined(__clang__)
  m.compiler = std::string("Clang ") + __clang_version__;
#elif defined(__GNUC__)
  m.compiler = std::string("GCC ") + __VERSION__;
#else
  m.compiler = "unknown";
#endif
  std::string build;
#ifdef BFAR_BENCH_BUILD
  build = BFAR_BENCH_BUILD;
#else
  build = "flags not recorded (CMake passes them as BFAR_BENCH_BUILD)";
#endif
#ifdef __OPTIMIZE__
  build += "; optimized";
#else
  build += "; NOT optimized";
#endif
#ifdef NDEBUG
  build += ", NDEBUG";
#endif
  m.build = build;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  m.date_utc = date;
  return m;
}

}  // namespace bfar::bench
