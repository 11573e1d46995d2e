// bfar detect INPUT: run one detector on one scan and write what was asked.
// Everything is computed before anything is written, and every file is
// written atomically, so a failure leaves no partial output.
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>

#include "bfar/apps/commands.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/scan_file.hpp"
#include "bfar/kernels/detector.hpp"
#include "bfar/kernels/registry.hpp"

namespace bfar::cli {
namespace {

struct DetectCommand {
  std::string input;
  std::string format = "auto";
  double resolution = 0.0438;
  std::string backend;
  DetectorOptions detector;
  std::string out_mask, out_points, out_threshold, out_noise;
  bool json = false;
};

template <class T>
std::string points_csv(const Detections& d, const ScanView<T>& scan) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "azimuth,bin,value,range_m,angle_rad\n";
  for (const Detection& p : d.points) {
    const double angle = scan.angles_rad.empty() ? evenly_spaced_angle(p.azimuth, scan.azimuths)
                                                 : scan.angles_rad[p.azimuth];
    csv << p.azimuth << ',' << p.bin << ',' << p.value << ',' << scan.range_of_bin(p.bin) << ','
        << angle << '\n';
  }
  return csv.str();
}

template <class T>
void run_on(const DetectCommand& o, const DetectorConfig& config, const Scan<T>& scan,
            const char* dtype) {
  const OutputRequest request{!o.out_mask.empty(), !o.out_threshold.empty(), !o.out_noise.empty()};
  Detector detector = o.backend.empty() ? Detector(config, request)
                                        : Detector(config, o.backend, request);
  Detections out;
  const auto start = std::chrono::steady_clock::now();
  detector.detect(scan.view(), out);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  const std::string csv = o.out_points.empty() ? std::string() : points_csv(out, scan.view());
  if (!o.out_mask.empty()) io::write_npy(o.out_mask, out.mask.data(), out.azimuths, out.bins);
  if (!o.out_threshold.empty())
    io::write_npy(o.out_threshold, out.threshold.data(), out.azimuths, out.bins);
  if (!o.out_noise.empty()) io::write_npy(o.out_noise, out.noise.data(), out.azimuths, out.bins);
  if (!o.out_points.empty()) io::write_text_atomically(o.out_points, csv);

  if (o.json) {
    nlohmann::json j{{"input", o.input},
                     {"backend", std::string(detector.backend().name())},
                     {"dtype", dtype},
                     {"azimuths", scan.azimuths},
                     {"bins", scan.bins},
                     {"detections", out.count()},
                     {"config", describe(config)},
                     {"scale", config.scale},
                     {"offset", config.offset},
                     {"ms", ms}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.input << ": " << scan.azimuths << " x " << scan.bins << " " << dtype << ", "
              << describe(config) << " on " << detector.backend().name() << ": " << out.count()
              << " detections (" << ms << " ms)\n";
  }
}

void run_detect(const DetectCommand& o) {
  const DetectorConfig config = to_config(o.detector);
  io::ScanReadOptions read;
  read.format = io::parse_scan_format(o.format);
  read.resolution_m = o.resolution;
  const io::AnyScan scan = io::read_scan(o.input, read);
  if (const auto* u8 = std::get_if<ScanU8>(&scan))
    run_on(o, config, *u8, "uint8");
  else
    run_on(o, config, std::get<ScanF32>(scan), "float32");
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto o = std::make_shared<DetectCommand>();
  auto* cmd = app.add_subcommand("detect", "Detect targets in one scan (Oxford radar PNG or .npy)");
  cmd->add_option("INPUT", o->input, "Scan file")->required();
  cmd->add_option("--format", o->format, "auto | oxford | npy")->capture_default_str();
  cmd->add_option("--resolution", o->resolution, "Metres per range bin")->capture_default_str();
  cmd->add_option("--backend", o->backend, "Backend to use [default: BFAR_BACKEND or the best]");
  add_detector_options(*cmd, o->detector);
  cmd->add_option("--out-mask", o->out_mask, "Write the 0/1 uint8 mask (azimuths x bins) as .npy");
  cmd->add_option("--out-points", o->out_points, "Write the detections as CSV");
  cmd->add_option("--out-threshold", o->out_threshold, "Write the float32 threshold map as .npy");
  cmd->add_option("--out-noise", o->out_noise, "Write the float32 noise-estimate map as .npy");
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->callback([o] { run_detect(*o); });
}

}  // namespace bfar::cli
