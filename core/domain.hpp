// The detection domain: what the stored values are mapped to before the
// noise estimate and the test (docs/architecture.md, *Conventions*).
//
// Navtech bins are log-compressed at about 0.5 dB per count, so
//   raw        v = x
//   amplitude  v = 10^(x/40)
//   power      v = 10^(x/20)
//
// uint8 scans use a 256-entry table of *fixed-point* values: the domain value
// of x is fixed[x] * 2^-frac_bits exactly, with fixed[x] = round(v(x) * 2^frac_bits).
// Window sums of fixed[] are exact 64-bit integer sums (modular prefix sums
// are exact too), so every backend — whatever its order of additions — gets
// the same noise estimate and bit-identical masks. The rounding changes a
// power-domain value by at most 2^-11 relative (about 0.002 dB).
// Float scans are mapped with std::pow in double.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "bfar/core/detector_config.hpp"

namespace bfar {

struct DomainTable {
  Domain domain = Domain::raw;
  int frac_bits = 0;              ///< fixed-point fraction bits
  double unit = 1.0;              ///< 2^-frac_bits
  std::array<std::uint64_t, 256> fixed{};  ///< fixed-point domain value of each uint8
  std::array<double, 256> value{};         ///< fixed[x] * unit, exactly
};

/// The table of a domain (built once, thread-safe).
const DomainTable& domain_table(Domain domain);

/// Domain value of a float sample (double precision).
inline double to_domain(double x, Domain domain) noexcept {
  switch (domain) {
    case Domain::amplitude: return std::pow(10.0, x / 40.0);
    case Domain::power: return std::pow(10.0, x / 20.0);
    case Domain::raw: break;
  }
  return x;
}

}  // namespace bfar
