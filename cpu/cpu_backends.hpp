// The CPU backends, for the registry (detector/backend_registry.cpp). Internal:
// users reach them through find_backend() and friends (detector/registry.hpp).
#pragma once

#include "bfar/core/backend.hpp"

namespace bfar::cpu {

/// The scalar reference, the oracle every other backend is tested against;
/// always built and always supported.
const Backend& scalar_backend();

/// AVX-512 (F + BW): 32 cells per step for CA/GO/SO, 64 for OS.
const Backend& avx512_backend();
/// AVX2: 16 cells per step for CA/GO/SO, 32 for OS.
const Backend& avx2_backend();

}  // namespace bfar::cpu
