// simulated_scans() and scan_stats(): the benchmark's input (input_scans.hpp).
#include "bfar/bench/input_scans.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "bfar/sim/simulator.hpp"

namespace bfar::bench {

std::vector<ScanU8> simulated_scans(std::size_t count, std::uint64_t seed) {
  sim::SimulatorConfig config;
  config.scenario = sim::Scenario::urban;
  config.seed = seed;
  config.frames = std::max<std::size_t>(count, 1);
  config.radar.azimuths = kAzimuths;
  config.radar.bins = kBins;
  const sim::Simulator simulator(config);
  sim::ScanRenderer renderer = simulator.make_renderer();
  std::vector<ScanU8> scans(count);
  for (std::size_t i = 0; i < count; ++i) simulator.render(i, renderer, scans[i]);
  return scans;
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
