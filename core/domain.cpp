#include "bfar/core/domain.hpp"

namespace bfar {
namespace {

// Fraction bits per domain, chosen so that 2*kMaxTrainPerSide cells of the
// largest value (x = 255) still sum below 2^64: power 10^12.75 * 2^10 * 2^11
// < 2^64, amplitude 10^6.375 * 2^24 * 2^11 < 2^57.
int frac_bits_of(Domain domain) {
  switch (domain) {
    case Domain::amplitude: return 24;
    case Domain::power: return 10;
    case Domain::raw: break;
  }
  return 0;
}

DomainTable make_table(Domain domain) {
  DomainTable t;
  t.domain = domain;
  t.frac_bits = frac_bits_of(domain);
  t.unit = std::ldexp(1.0, -t.frac_bits);
  for (int x = 0; x < 256; ++x) {
    const double v = std::ldexp(to_domain(x, domain), t.frac_bits);
    t.fixed[static_cast<std::size_t>(x)] = static_cast<std::uint64_t>(std::llround(v));
    t.value[static_cast<std::size_t>(x)] =
        static_cast<double>(t.fixed[static_cast<std::size_t>(x)]) * t.unit;
  }
  return t;
}

}  // namespace

const DomainTable& domain_table(Domain domain) {
  static const DomainTable raw = make_table(Domain::raw);
  static const DomainTable amplitude = make_table(Domain::amplitude);
  static const DomainTable power = make_table(Domain::power);
  switch (domain) {
    case Domain::amplitude: return amplitude;
    case Domain::power: return power;
    case Domain::raw: break;
  }
  return raw;
}

}  // namespace bfar
