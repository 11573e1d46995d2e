#include "bfar/eval/benchmark_detectors.hpp"

#include <cmath>
#include <sstream>

#include "bfar/core/threshold_math.hpp"
#include "bfar/eval/grid/spec.hpp"

namespace bfar::eval {
namespace {

std::string compact(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

NamedDetector bfar_with(double a, double b) {
  DetectorConfig c = GridSpec::paper_window();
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

}  // namespace bfar::eval
