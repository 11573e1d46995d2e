// bfar demo: the main job until odometry exists. BFAR, CA-CFAR and
// k-strongest side by side on the built-in scan, with measured against
// predicted false-alarm and detection rates, and the time per scan.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "bfar/apps/commands.hpp"
#include "bfar/apps/demo_scan.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/detector/registry.hpp"
#include "bfar/core/threshold_math.hpp"

namespace bfar::cli {
namespace {

struct DemoOptions {
  std::uint64_t seed = 1;
  int repeats = 9;
  std::string backend;
  bool json = false;
};

struct Row {
  std::string name;
  DetectorConfig config;
  bool predicted = false;  ///< closed forms apply (exponential noise, power domain)
};

struct Rates {
  double pfa = 0, pd = 0;  ///< measured
  double pfa_model = 0, pd_model = 0;
  std::size_t noise_cells = 0, targets = 0, detections = 0;
};

// Noise cells: full windows, no target in the window. Targets: full windows.
Rates measure(const DemoScan& demo, const Row& row, const Detections& d) {
  const DetectorConfig& c = row.config;
  const std::size_t bins = demo.counts.bins;
  const std::size_t reach = static_cast<std::size_t>(c.train + c.guard);
  const WindowCells full{c.train, c.train};
  const Estimator est = estimator_at(c, full);
  Rates r;
  r.detections = d.count();
  double false_alarms = 0, pfa_sum = 0;
  for (const DemoTarget& t : demo.targets) {
    for (std::size_t i = reach; i + reach < bins; ++i) {
      if (i + reach >= t.bin && i <= t.bin + reach) continue;
      const std::size_t cell = t.azimuth * bins + i;
      ++r.noise_cells;
      false_alarms += d.mask[cell];
      if (row.predicted)
        pfa_sum += pfa(est, full, c.scale, c.offset, demo.noise_power[cell]);
    }
    const std::size_t cell = t.azimuth * bins + t.bin;
    ++r.targets;
    r.pd += d.mask[cell];
    if (row.predicted) r.pd_model += pd(est, full, c.scale, c.offset, demo.noise_power[cell], t.snr);
  }
  r.pfa = false_alarms / static_cast<double>(r.noise_cells);
  r.pfa_model = pfa_sum / static_cast<double>(r.noise_cells);
  r.pd /= static_cast<double>(r.targets);
  r.pd_model /= static_cast<double>(r.targets);
  return r;
}

template <class T>
double median_ms(Detector& detector, const Scan<T>& scan, Detections& out, int repeats) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    detector.detect(scan.view(), out);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

std::vector<Row> demo_rows() {
  const WindowCells full{20, 20};
  DetectorConfig bfar;  // CA, 20 training + 2 guard cells per side
  bfar.domain = Domain::power;
  bfar.scale = scale_for_pfa_ub(Estimator{}, full, 1e-2);
  bfar.offset = 60.0;  // 3x the far-range noise power: Pfa falls where the floor is low
  DetectorConfig cfar = bfar;
  cfar.detector = DetectorKind::cfar;
  cfar.offset = 0.0;
  cfar.scale = scale_for_pfa_ub(Estimator{}, full, 1e-3);
  DetectorConfig cfar_low = cfar;
  cfar_low.scale = scale_for_pfa_ub(Estimator{}, full, 1e-5);
  DetectorConfig k12;  // CFEAR's baseline on the stored counts
  k12.detector = DetectorKind::kstrongest;
  k12.k = 12;
  k12.z_min = 55.0;
  return {{"BFAR  (Pfa_ub 1e-2, b 60)", bfar, true},
          {"CA-CFAR (Pfa 1e-3)", cfar, true},
          {"CA-CFAR (Pfa 1e-5)", cfar_low, true},
          {"k-strongest (k 12, z_min 55)", k12, false}};
}

void run_demo(const DemoOptions& o) {
  const DemoScan demo = make_demo_scan(o.seed);
  const Backend& backend = o.backend.empty() ? active_backend() : find_backend(o.backend);
  const OutputRequest mask_only{true, false, false};
  nlohmann::json rows = nlohmann::json::array();
  Detections out;
  for (const Row& row : demo_rows()) {
    Detector detector(row.config, backend, mask_only);
    detector.detect(demo.counts_u8.view(), out);
    const Rates u8 = measure(demo, row, out);
    const double ms_u8 = median_ms(detector, demo.counts_u8, out, o.repeats);
    detector.detect(demo.counts.view(), out);
    const Rates f32 = measure(demo, row, out);
    const double ms_f32 = median_ms(detector, demo.counts, out, o.repeats);
    nlohmann::json j{{"name", row.name},
                     {"config", describe(row.config)},
                     {"detections", f32.detections},
                     {"noise_cells", f32.noise_cells},
                     {"targets", f32.targets},
                     {"pfa_measured", f32.pfa},
                     {"pd_measured", f32.pd},
                     {"pfa_measured_u8", u8.pfa},
                     {"pd_measured_u8", u8.pd},
                     {"ms_per_scan_f32", ms_f32},
                     {"ms_per_scan_u8", ms_u8}};
    j["pfa_predicted"] = row.predicted ? nlohmann::json(f32.pfa_model) : nlohmann::json();
    j["pd_predicted"] = row.predicted ? nlohmann::json(f32.pd_model) : nlohmann::json();
    rows.push_back(j);
  }
  nlohmann::json report{{"backend", std::string(backend.name())},
                        {"scan", {{"azimuths", demo.counts.azimuths},
                                  {"bins", demo.counts.bins},
                                  {"seed", o.seed}}},
                        {"detectors", rows}};
  if (o.json) {
    std::cout << report.dump(2) << "\n";
    return;
  }
  const auto num = [](const nlohmann::json& v, int digits, bool sci) {
    if (v.is_null()) return std::string("-");
    std::ostringstream s;
    if (sci) s << std::scientific;
    else s << std::fixed;
    s << std::setprecision(digits) << v.get<double>();
    return s.str();
  };
  std::cout << "bfar demo: built-in scan " << demo.counts.azimuths << " x " << demo.counts.bins
            << " (exponential speckle over a range- and azimuth-varying floor, one Swerling-I\n"
            << "target per azimuth); detection in the power domain, 20 training + 2 guard cells"
            << " per side; backend " << backend.name() << "\n\n";
  std::cout << std::left << std::setw(30) << "detector" << std::right << std::setw(11)
            << "detections" << std::setw(13) << "Pfa meas." << std::setw(13) << "Pfa pred."
            << std::setw(13) << "Pfa uint8" << std::setw(9) << "Pd meas." << std::setw(9)
            << "Pd pred." << std::setw(12) << "ms f32" << std::setw(10) << "ms uint8" << "\n";
  for (const auto& r : rows)
    std::cout << std::left << std::setw(30) << r["name"].get<std::string>() << std::right
              << std::setw(11) << r["detections"].get<std::size_t>() << std::setw(13)
              << num(r["pfa_measured"], 2, true) << std::setw(13) << num(r["pfa_predicted"], 2, true)
              << std::setw(13) << num(r["pfa_measured_u8"], 2, true) << std::setw(9)
              << num(r["pd_measured"], 3, false) << std::setw(9) << num(r["pd_predicted"], 3, false)
              << std::setw(12) << num(r["ms_per_scan_f32"], 2, false) << std::setw(10)
              << num(r["ms_per_scan_u8"], 2, false) << "\n";
  std::cout << "\nPfa pred.: pfa_ub(a) * exp(-b/mu) averaged over the noise cells (threshold_math.hpp)."
            << "\nBFAR bounds the false alarms by Pfa_ub and lowers them where the floor is low;"
            << "\nCA-CFAR keeps them constant; k-strongest keeps a fixed count per azimuth."
            << "\nPfa uint8: the same scan rounded to whole counts as the sensor stores it."
            << "\nTimes: median of " << o.repeats << " runs of one scan.\n";
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* cmd = app.add_subcommand("demo", "Detectors side by side on the built-in scan");
  cmd->add_option("--seed", o->seed, "Seed of the built-in scan")->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timed runs per detector")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--backend", o->backend, "Backend [default: BFAR_BACKEND or the best]");
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->callback([o] { run_demo(*o); });
}

}  // namespace bfar::cli
