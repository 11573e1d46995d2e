// Deterministic random numbers for the simulator.
//
// Every random choice of a simulated sequence is a pure function of the
// user's seed: the world and the trajectory draw from streams derived from
// (seed, purpose), and scan i draws its speckle from the stream derived from
// (seed, i). No stream depends on another stream's consumption or on the
// thread that renders a scan, so a sequence is bit-identical whatever the
// thread count.
//
// - SplitMix64 (Steele, Lea, Flood 2014) seeds and hashes; mix64() is its
//   finalizer, a bijection of 64-bit words with good avalanche.
// - Xoshiro256pp (Blackman, Vigna 2018, "xoshiro256++") is the generator of
//   the hot loops: a few ALU operations per 64 bits, all bits usable.
//
// One draw per operand: C++ leaves the order in which a call's arguments
// (and most operators' operands) are evaluated unspecified, and GCC and clang
// differ, so `f(rng.uniform(), rng.uniform())` builds a different world under
// each compiler. Draws that feed one expression are named locals, in
// declarators or statements of their own (those are sequenced); where the
// scenes needed this, the locals keep the order the GCC build drew in, so
// the sequences GCC wrote before are unchanged.
//
// Header-only, no allocation, no global state; a generator object must not
// be shared between threads without synchronization (each stream is cheap
// to create, so create one per task instead).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace bfar::sim {

/// SplitMix64's output function: a 64-bit bijection with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// An order-sensitive hash of two words (stream derivation, lattice noise).
constexpr std::uint64_t hash_combine(std::uint64_t a, std::uint64_t b) noexcept {
  return mix64(a ^ (mix64(b) + 0x632be59bd9b4e019ULL + (a << 6) + (a >> 2)));
}

/// The seed of stream `index` of `purpose` for user seed `seed`.
constexpr std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t purpose,
                                    std::uint64_t index = 0) noexcept {
  return hash_combine(hash_combine(seed, purpose), index);
}

/// A uniform double in [0, 1) from the top 53 bits of `bits`.
constexpr double unit_double(std::uint64_t bits) noexcept {
  return static_cast<double>(bits >> 11) * 0x1.0p-53;
}

/// A deterministic uniform in [0, 1) for a key (no generator state).
constexpr double hash_uniform(std::uint64_t key) noexcept { return unit_double(mix64(key)); }

class Xoshiro256pp {
 public:
  explicit Xoshiro256pp(std::uint64_t seed) noexcept {
    // SplitMix64 expansion of the seed (the authors' recommendation): never all zero.
    for (std::uint64_t& word : s_) {
      seed += 0x9e3779b97f4a7c15ULL;
      word = mix64(seed - 0x9e3779b97f4a7c15ULL);
    }
  }

  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() noexcept { return unit_double(next()); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// True with probability p.
  bool bernoulli(double p) noexcept { return uniform() < p; }
  /// Uniform integer in [lo, hi] (hi - lo small: the modulo bias is < 2^-40).
  int integer(int lo, int hi) noexcept {
    const auto span = static_cast<std::uint64_t>(hi - lo) + 1;
    return lo + static_cast<int>(next() % span);
  }
  /// Standard normal (Box-Muller; world generation only, not a hot loop).
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double normal(double mean, double sd) noexcept { return mean + sd * normal(); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << k) | (x >> (64 - k));
  }
  std::uint64_t s_[4];
};

/// Purposes of the derived streams (part of the determinism contract: changing
/// one changes every sequence).
enum class Stream : std::uint64_t {
  route = 1,
  speed = 2,
  world = 3,
  sensor = 4,
  scan = 5,
  traffic = 6,
};

inline std::uint64_t stream_seed(std::uint64_t seed, Stream purpose,
                                 std::uint64_t index = 0) noexcept {
  return stream_seed(seed, static_cast<std::uint64_t>(purpose), index);
}

}  // namespace bfar::sim
