#include <array>
#include <cstdlib>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"

#include "bfar/cpu/cpu_backends.hpp"
#if BFAR_HAVE_OPENCL
#include "bfar/opencl/opencl_backend.hpp"
#endif

namespace bfar {
namespace {

std::string list_of(std::span<const Backend* const> backends) {
  std::string names;
  for (const Backend* b : backends) {
    if (!names.empty()) names += ", ";
    names += std::string(b->name()) + (b->supported() ? "" : " (not supported here)");
  }
  return names;
}

}  // namespace

const Backend& select_backend(std::string_view forced) {
  if (!forced.empty()) {
    try {
      return find_backend(forced);
    } catch (const BackendError& e) {
      throw BackendError(std::string("BFAR_BACKEND: ") + e.what());
    }
  }
  for (const Backend* b : compiled_backends())
    if (b->supported()) return *b;
  return scalar_backend();  // always supported, so the loop has already found it
}

std::span<const Backend* const> compiled_backends() {
  // Best CPU backend first; device backends only when named.
  static const auto backends = std::to_array<const Backend*>({
#if BFAR_HAVE_SIMD
      &cpu::avx512_backend(),
      &cpu::avx2_backend(),
#endif
      &cpu::scalar_backend(),
#if BFAR_HAVE_OPENCL
      // After scalar on purpose: selection takes the first supported backend,
      // and a device backend must never be picked for single scans unasked.
      &opencl::opencl_backend(),
#endif
  });
  return backends;
}

const Backend& find_backend(std::string_view name) {
  for (const Backend* b : compiled_backends()) {
    if (b->name() != name) continue;
    if (!b->supported()) {
      const std::string reason = b->unsupported_reason();
      throw BackendError("backend '" + std::string(name) +
                         "' is compiled in but not supported on this machine" +
                         (reason.empty() ? "" : " (" + reason + ")") +
                         "; available: " + list_of(compiled_backends()));
    }
    return *b;
  }
  throw BackendError("unknown backend '" + std::string(name) +
                     "'; compiled in: " + list_of(compiled_backends()));
}

const Backend& active_backend() {
  // Resolved once; a failed resolution (bad BFAR_BACKEND) is re-thrown on
  // every call rather than silently replaced by another backend.
  static const Backend* const active = [] {
    const char* forced = std::getenv("BFAR_BACKEND");
    return &select_backend(forced == nullptr ? "" : forced);
  }();
  return *active;
}

const Backend& scalar_backend() { return cpu::scalar_backend(); }

}  // namespace bfar
