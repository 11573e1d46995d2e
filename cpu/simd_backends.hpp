// The vectorized CPU backends, for the registry (kernels/backend_registry.cpp).
#pragma once

#include "bfar/kernels/backend.hpp"

namespace bfar::cpu {

/// AVX-512 (F + BW): 32 cells per step for CA/GO/SO, 64 for OS.
const Backend& avx512_backend();
/// AVX2: 16 cells per step for CA/GO/SO, 32 for OS.
const Backend& avx2_backend();

}  // namespace bfar::cpu
