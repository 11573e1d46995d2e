// Test parameters over every compiled backend. A backend this machine cannot
// run (AVX-512 on an AVX2 CPU, OpenCL without a device) stays in the list and
// each of its tests is reported as SKIPPED with the reason, so the output
// shows what was not checked instead of leaving it out silently.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "bfar/detector/registry.hpp"

namespace bfar::test {

inline std::vector<std::string> compiled_backend_names() {
  std::vector<std::string> names;
  for (const Backend* b : compiled_backends()) names.emplace_back(b->name());
  return names;
}

/// The compiled backends that are checked against the scalar oracle: all but
/// the oracle itself (which is checked against the naive implementation,
/// naive_reference.hpp, instead of against itself).
inline std::vector<std::string> fast_backend_names() {
  std::vector<std::string> names;
  for (const Backend* b : compiled_backends())
    if (b->name() != scalar_backend().name()) names.emplace_back(b->name());
  return names;
}

/// Call first in a test over `name`: skips it when the backend cannot run here.
inline void skip_unless_supported(std::string_view name) {
  for (const Backend* b : compiled_backends()) {
    if (b->name() != name || b->supported()) continue;
    const std::string reason = b->unsupported_reason();
    GTEST_SKIP() << "backend " << name << " is compiled but not supported on this machine"
                 << (reason.empty() ? "" : " (" + reason + ")");
  }
}

}  // namespace bfar::test
