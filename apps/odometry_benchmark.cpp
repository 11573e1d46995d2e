#include "bfar/apps/odometry_benchmark.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "bfar/apps/progress.hpp"
#include "bfar/eval/grid/spec.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"
#include "bfar/sim/sequence_writer.hpp"
#include "bfar/sim/simulator.hpp"

namespace bfar::cli {
namespace {

// Bump when the simulator's output changes, so old caches are not reused.
constexpr int kSimCacheVersion = 5;

std::string compact(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

odometry::OdometryConfig odometry_preset_for(const std::string& preset, io::DatasetFormat format) {
  const char* dataset = format == io::DatasetFormat::mulran   ? "mulran"
                        : format == io::DatasetFormat::boreas ? "boreas"
                                                              : "oxford";
  odometry::OdometryConfig c = odometry::preset(preset, dataset);
  c.reverse_sweep = false;
  return c;
}

std::filesystem::path benchmark_cache_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("BFAR_CACHE_DIR"); env != nullptr && *env != '\0')
    dir = env;
  else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    dir = std::filesystem::path(xdg) / "bfar";
  else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    dir = std::filesystem::path(home) / ".cache" / "bfar";
  else
    dir = std::filesystem::temp_directory_path() / "bfar-cache";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the cache folder: " + ec.message());
  return dir;
}

std::filesystem::path benchmark_sequence(const std::filesystem::path& cache, sim::Scenario scenario,
                                         int threads, bool quiet) {
  sim::SimulatorConfig config;
  config.scenario = scenario;
  config.seed = 1;
  config.length_m = kBenchmarkLengthM;
  const std::string name = "sim-v" + std::to_string(kSimCacheVersion) + "-" +
                           std::string(sim::scenario_name(scenario)) + "-seed1-" +
                           compact(kBenchmarkLengthM) + "m";
  const std::filesystem::path dir = cache / name;
  if (std::filesystem::is_directory(dir)) return dir;
  const sim::Simulator simulator(config);
  if (!quiet && stderr_is_terminal())
    std::fprintf(stderr, "bfar: simulating %s (%zu scans) into %s\n", name.c_str(),
                 simulator.frames(), dir.string().c_str());
  sim::WriteOptions options;
  options.threads = threads;
  sim::write_oxford_sequence(simulator, dir, options);
  return dir;
}

NamedDetector bfar_with(double a, double b) {
  DetectorConfig c = eval::GridSpec::paper_window();
  c.scale = a;
  c.offset = b;
  validate(c);
  return {"bfar-a" + compact(a) + "-b" + compact(b), c,
          "BFAR CA " + std::to_string(c.train) + "+" + std::to_string(c.guard) + " per side, " +
              std::string(to_string(c.domain)) + ", a=" + compact(a) + " b=" + compact(b)};
}

NamedDetector paper_bfar() {
  NamedDetector d = bfar_with(1.0, 20.0);
  d.name = "bfar-paper";
  d.description += " (the paper's learned parameters)";
  return d;
}

std::vector<NamedDetector> bfar_sweep() {
  std::vector<NamedDetector> sweep;
  for (double a : {0.5, 1.0, 2.0})
    for (double b : {10.0, 20.0, 30.0}) sweep.push_back(bfar_with(a, b));
  return sweep;
}

NamedDetector kstrongest_of(const DetectorConfig& preset_detector) {
  return {"kstrongest", preset_detector,
          "k-strongest k=" + std::to_string(preset_detector.k) +
              " z_min=" + compact(preset_detector.z_min) + " (the preset's CFEAR filter)"};
}

NamedDetector cfar_at(double pfa) {
  const DetectorConfig c = ca_cfar(pfa);
  // "cfar-1e-2" for powers of ten, else "cfar-0.005".
  const double exponent = std::round(std::log10(pfa));
  const std::string name = std::abs(std::pow(10.0, exponent) - pfa) <= 1e-12 * pfa
                               ? "cfar-1e" + std::to_string(static_cast<int>(exponent))
                               : "cfar-" + compact(pfa);
  return {name, c, "CA-CFAR 20+2 per side, power domain, Pfa=" + compact(pfa)};
}

}  // namespace bfar::cli
