// The random numbers of the benchmark inputs: splitmix64, tiny, fast, and the
// same sequence on every platform, so a seed always gives the same scan.
// Internal to bfar::bench (not installed).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace bfar::bench {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double range(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi).
  std::ptrdiff_t index(std::ptrdiff_t lo, std::ptrdiff_t hi) {
    return lo + static_cast<std::ptrdiff_t>(uniform() * static_cast<double>(hi - lo));
  }
  /// Exp(1): the speckle of a square-law detector.
  double exponential() { return -std::log1p(-uniform()); }

 private:
  std::uint64_t state_;
};

}  // namespace bfar::bench
