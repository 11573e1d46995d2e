#include <cstdlib>
#include <string>
#include <string_view>

#include "bfar/core/error.hpp"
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

Avx512Screen avx512_screen_for_this_cpu() {
  const char* forced = std::getenv("BFAR_AVX512_SCREEN");
  if (forced != nullptr && *forced != '\0') {
    const std::string_view value(forced);
    if (value == "512") return Avx512Screen::wide;
    if (value == "256") return Avx512Screen::avx2;
    throw BackendError("BFAR_AVX512_SCREEN: '" + std::string(value) +
                       "' is not a screen width; use 512 (AVX-512's own) or 256 (AVX2's)");
  }
  return __builtin_cpu_is("amd") ? Avx512Screen::wide : Avx512Screen::avx2;
}

}  // namespace bfar::cpu
