#include "bfar/apps/demo_scan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace bfar::cli {

DemoScan make_demo_scan(std::uint64_t seed) {
  constexpr std::size_t kAzimuths = 400, kBins = 3768;
  DemoScan demo;
  demo.counts = ScanF32::zeros(kAzimuths, kBins, 0.0438);
  demo.counts_u8 = ScanU8::zeros(kAzimuths, kBins, 0.0438);
  demo.noise_power.resize(kAzimuths * kBins);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto exponential = [&](double mean) { return -mean * std::log1p(-uniform(rng)); };

  for (std::size_t a = 0; a < kAzimuths; ++a) {
    const double azimuth_db =
        2.0 * std::sin(3.0 * 2.0 * std::numbers::pi * static_cast<double>(a) / kAzimuths);
    DemoTarget target;
    target.azimuth = a;
    target.bin = 100 + static_cast<std::size_t>(uniform(rng) * (kBins - 200));
    target.snr = std::pow(10.0, (8.0 + 17.0 * uniform(rng)) / 10.0);
    demo.targets.push_back(target);
    for (std::size_t i = 0; i < kBins; ++i) {
      const double floor_db = 13.0 + 17.0 * std::exp(-static_cast<double>(i) / 1000.0);
      const double mu = std::pow(10.0, (floor_db + azimuth_db) / 10.0);
      demo.noise_power[a * kBins + i] = mu;
      const double power = exponential(i == target.bin ? mu * (1.0 + target.snr) : mu);
      const double counts = 20.0 * std::log10(std::max(power, 1e-30));
      demo.counts.at(a, i) = static_cast<float>(counts);
      demo.counts_u8.at(a, i) =
          static_cast<std::uint8_t>(std::clamp(std::lround(counts), 0L, 255L));
    }
  }
  return demo;
}

}  // namespace bfar::cli
