#include "bfar/cpu/row_ops.hpp"

namespace bfar::cpu {

// __builtin_cpu_supports reads CPUID once (libgcc) and accounts for the OS
// having enabled the AVX / AVX-512 register state (XCR0).
bool cpu_supports_avx2() noexcept {
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
         __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
}

bool cpu_supports_avx512() noexcept {
  return cpu_supports_avx2() && __builtin_cpu_supports("avx512f") &&
         __builtin_cpu_supports("avx512bw");
}

}  // namespace bfar::cpu
