// make_navtech_scan() and scan_stats(): the model of a Navtech scan whose
// parameters are tuned to Oxford's statistics (see navtech_scan.hpp).
#include "bfar/bench/navtech_scan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "bfar/bench/rng.hpp"

namespace bfar::bench {
namespace {

/// Linear power of a level in counts (0.5 dB per count: count = 20 log10 P).
double power_of(double counts) { return std::pow(10.0, counts / 20.0); }

// Model parameters (counts = 0.5 dB), tuned so that the 400 x 3768 scan has
// Oxford's statistics (docs/architecture.md, *The simulator's radar model*): see scan_stats().
constexpr double kFloorFar = 2.5;        // noise floor at far range
constexpr double kFloorNear = 26.0;      // ... at zero range
constexpr double kFloorDecayBins = 700;  // e-folding of the floor over range
constexpr double kFloorWobble = 1.5;     // azimuth variation of the floor (+-)
constexpr double kHousing = 70.0;        // near-range housing return, first 50 bins
constexpr double kWalls = 80, kWallLo = 60, kWallHi = 90;  // per reference scan
constexpr double kVegetation = 20, kVegLo = 26, kVegHi = 42;
constexpr double kPoints = 300, kPointLo = 40, kPointHi = 85;

/// Adds power to a cell; azimuth wraps (the scan is a full turn), range does not.
struct PowerMap {
  std::vector<float>& power;
  std::ptrdiff_t azimuths, bins;
  void add(std::ptrdiff_t a, std::ptrdiff_t b, double counts) const {
    if (b < 0 || b >= bins) return;
    a = ((a % azimuths) + azimuths) % azimuths;
    power[static_cast<std::size_t>(a * bins + b)] += static_cast<float>(power_of(counts));
  }
};

std::size_t scaled_count(double per_reference_scan, std::size_t azimuths, std::size_t bins) {
  const double area = static_cast<double>(azimuths * bins) / static_cast<double>(kAzimuths * kBins);
  return static_cast<std::size_t>(std::max(1.0, std::round(per_reference_scan * area)));
}

}  // namespace

ScanU8 make_navtech_scan(std::uint64_t seed, std::size_t azimuths, std::size_t bins) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  if (azimuths == 0 || bins == 0) return scan;
  Rng rng(seed * 0x2545F4914F6CDD1Dull + 0x1234567u);
  const auto A = static_cast<std::ptrdiff_t>(azimuths);
  const auto B = static_cast<std::ptrdiff_t>(bins);

  // Mean noise power: a floor falling with range times an azimuth wobble.
  std::vector<float> power(azimuths * bins);
  std::vector<double> floor_of_bin(bins);
  for (std::size_t b = 0; b < bins; ++b)
    floor_of_bin[b] = power_of(kFloorFar + (kFloorNear - kFloorFar) *
                                               std::exp(-static_cast<double>(b) / kFloorDecayBins));
  const double phase = rng.range(0.0, 2.0 * std::numbers::pi);
  for (std::size_t a = 0; a < azimuths; ++a) {
    const double wobble =
        power_of(kFloorWobble * std::sin(6.0 * std::numbers::pi * static_cast<double>(a) /
                                             static_cast<double>(azimuths) +
                                         phase));
    float* row = power.data() + a * bins;
    for (std::size_t b = 0; b < bins; ++b) row[b] = static_cast<float>(floor_of_bin[b] * wobble);
  }
  const PowerMap map{power, A, B};

  // Building walls: 3..10 bins thick, a sloped range across 8..60 azimuths,
  // a decaying tail behind (multipath, the inside of the building).
  for (std::size_t w = 0, n = scaled_count(kWalls, azimuths, bins); w < n; ++w) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t span = rng.index(8, 60);
    const double r0 =
        rng.range(200.0, 3400.0) * static_cast<double>(B) / static_cast<double>(kBins);
    const double slope = rng.range(-8.0, 8.0);
    const double strength = rng.range(kWallLo, kWallHi);
    const double thickness = rng.range(3.0, 10.0);
    for (std::ptrdiff_t k = 0; k < span; ++k) {
      const auto front = static_cast<std::ptrdiff_t>(r0 + slope * static_cast<double>(k));
      const double s = strength + rng.range(-6.0, 3.0);
      for (std::ptrdiff_t d = -3; d < 60; ++d) {
        const double dd = static_cast<double>(d);
        const double c =
            dd <= thickness ? s - (d < 0 ? -8.0 * dd : 0.0) : s - 10.0 - 0.5 * (dd - thickness);
        map.add(a0 + k, front + d, c);
      }
    }
  }
  // Extended returns (vegetation, parked cars): raised patches.
  for (std::size_t v = 0, n = scaled_count(kVegetation, azimuths, bins); v < n; ++v) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t span = rng.index(4, 30);
    const std::ptrdiff_t b0 = rng.index(100, std::max<std::ptrdiff_t>(101, B * 3000 / 3768));
    const std::ptrdiff_t length = rng.index(30, 300);
    const double s = rng.range(kVegLo, kVegHi);
    for (std::ptrdiff_t k = 0; k < span; ++k)
      for (std::ptrdiff_t d = 0; d < length; ++d) map.add(a0 + k, b0 + d, s - rng.range(0.0, 6.0));
  }
  // Point targets (poles, signs), spread over the beam and the range cell.
  for (std::size_t t = 0, n = scaled_count(kPoints, azimuths, bins); t < n; ++t) {
    const std::ptrdiff_t a0 = rng.index(0, A);
    const std::ptrdiff_t b0 = rng.index(std::min<std::ptrdiff_t>(60, B - 1), B);
    const double s = rng.range(kPointLo, kPointHi);
    for (std::ptrdiff_t da = -1; da <= 1; ++da)
      for (std::ptrdiff_t db = -1; db <= 1; ++db)
        map.add(
            a0 + da, b0 + db,
            s - 6.0 * static_cast<double>(std::abs(da)) - 8.0 * static_cast<double>(std::abs(db)));
  }
  // The housing return in the first bins.
  for (std::ptrdiff_t a = 0; a < A; ++a)
    for (std::ptrdiff_t b = 0; b < std::min<std::ptrdiff_t>(50, B); ++b)
      map.add(a, b, kHousing - 0.5 * static_cast<double>(b));

  // Speckle (exponential power) and log compression to counts.
  for (std::size_t i = 0; i < power.size(); ++i) {
    const double p = static_cast<double>(power[i]) * rng.exponential();
    const double counts = p > 0.0 ? std::nearbyint(20.0 * std::log10(p)) : 0.0;
    scan.data[i] = static_cast<std::uint8_t>(std::clamp(counts, 0.0, 255.0));
  }
  return scan;
}

ScanStats scan_stats(const ScanViewU8& scan) {
  ScanStats s;
  std::array<std::size_t, 256> histogram{};
  for (std::size_t a = 0; a < scan.azimuths; ++a)
    for (std::size_t b = 0; b < scan.bins; ++b) ++histogram[scan.row(a)[b]];
  const std::size_t n = scan.azimuths * scan.bins;
  if (n == 0) return s;
  double sum = 0.0, sum2 = 0.0;
  std::size_t seen = 0;
  bool have_p99 = false;
  for (int v = 0; v < 256; ++v) {
    const std::size_t h = histogram[static_cast<std::size_t>(v)];
    const double x = static_cast<double>(v);
    sum += x * static_cast<double>(h);
    sum2 += x * x * static_cast<double>(h);
    seen += h;
    if (!have_p99 && static_cast<double>(seen) >= 0.99 * static_cast<double>(n)) {
      s.p99 = v;
      have_p99 = true;
    }
    if (h > 0) s.max = v;
  }
  const double count = static_cast<double>(n);
  s.mean = sum / count;
  s.stddev = std::sqrt(std::max(0.0, sum2 / count - s.mean * s.mean));
  s.zero_fraction = static_cast<double>(histogram[0]) / count;
  return s;
}

}  // namespace bfar::bench
