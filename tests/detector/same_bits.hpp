// Map comparison of the detector tests: float maps as bit patterns, so NaN
// (untested cells) compares equal to NaN and -0 differs from +0.
#pragma once

#include <cstring>
#include <vector>

namespace bfar::test {

/// Same size and the same bytes. Sizes first: memcmp over one map's length
/// would read past a shorter one. Empty maps have null data(), and memcmp on
/// a null pointer is undefined even for size 0, so they compare by size alone.
inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace bfar::test
