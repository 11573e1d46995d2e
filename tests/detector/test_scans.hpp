// Scan builders shared by the kernel tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <vector>

#include "bfar/core/scan.hpp"

namespace bfar::test {

/// A one-azimuth scan holding `values`, 1 m per bin so bin i lies at i + 0.5 m.
template <class T>
Scan<T> one_row(std::initializer_list<double> values) {
  Scan<T> scan = Scan<T>::zeros(1, values.size(), 1.0);
  std::size_t i = 0;
  for (double v : values) scan.data[i++] = static_cast<T>(v);
  return scan;
}

/// Uniform random uint8 scan (deterministic for a seed).
inline ScanU8 random_u8(std::size_t azimuths, std::size_t bins, std::uint64_t seed,
                        int lo = 0, int hi = 255) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> value(lo, hi);
  for (auto& x : scan.data) x = static_cast<std::uint8_t>(value(rng));
  return scan;
}

}  // namespace bfar::test

namespace bfar::test {

/// A Navtech-like uint8 scan: exponential speckle over a noise floor that
/// falls with range and varies with azimuth, a few strong targets, log
/// compressed at 0.5 dB per count (x = 20 log10(power)), clipped to 0..255.
inline ScanU8 navtech_like(std::size_t azimuths, std::size_t bins, std::uint64_t seed) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (std::size_t a = 0; a < azimuths; ++a) {
    const double azimuth_gain = 1.0 + 0.5 * std::sin(0.05 * static_cast<double>(a));
    for (std::size_t i = 0; i < bins; ++i) {
      const double floor = azimuth_gain * (2.0 + 40.0 * std::exp(-static_cast<double>(i) / 300.0));
      double power = -floor * std::log(1.0 - uniform(rng));
      if ((i + 7 * a) % 97 == 0) power *= 300.0;  // a target
      const double x = 20.0 * std::log10(std::max(power, 1e-9));
      scan.data[a * bins + i] = static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
    }
  }
  return scan;
}

}  // namespace bfar::test
