// bfar detect INPUT...: run one detector on one scan and write what was
// asked, or on several scans at once (BatchDetector, --threads) and report
// each. Inputs are single scans of any supported dataset (Oxford, Boreas,
// MulRan, RADIATE PNGs) or .npy arrays, the format decided from the file and
// its folder (io/any_scan.hpp) unless --format names it; the dataset preset
// gives the resolution unless --resolution overrides it. Everything is
// computed before anything is written, and every file is written
// atomically, so a failure leaves no partial output.
#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <variant>
#include <vector>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/detector/batch_detector.hpp"
#include "bfar/io/any_scan.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/io/npy.hpp"
#include "bfar/io/scan_file.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar::cli {
namespace {

struct DetectCommand {
  std::vector<std::string> inputs;
  std::string format = "auto";
  std::optional<double> resolution;  ///< default: the dataset preset's (npy: 0.0438)
  std::string backend;
  DetectorOptions detector;
  std::string out_mask, out_points, out_threshold, out_noise;
  bool json = false;
  int threads = 0;  ///< several inputs: 0 = BFAR_THREADS or all cores
};

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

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
            const char* dtype, const io::AnyScanFile& file) {
  const OutputRequest request{!o.out_mask.empty(), !o.out_threshold.empty(), !o.out_noise.empty()};
  Detector detector =
      o.backend.empty() ? Detector(config, request) : Detector(config, o.backend, request);
  Detections out;
  const auto start = std::chrono::steady_clock::now();
  detector.detect(scan.view(), out);
  const double ms = ms_since(start);

  const std::string csv = o.out_points.empty() ? std::string() : points_csv(out, scan.view());
  if (!o.out_mask.empty()) io::write_npy(o.out_mask, out.mask.data(), out.azimuths, out.bins);
  if (!o.out_threshold.empty())
    io::write_npy(o.out_threshold, out.threshold.data(), out.azimuths, out.bins);
  if (!o.out_noise.empty()) io::write_npy(o.out_noise, out.noise.data(), out.azimuths, out.bins);
  if (!o.out_points.empty()) io::write_text_atomically(o.out_points, csv);

  if (o.json) {
    nlohmann::json j{{"input", o.inputs.front()},
                     {"backend", std::string(detector.backend().name())},
                     {"threads", 1},  // one scan runs on one thread
                     {"dtype", dtype},
                     {"format", io::to_string(file.format)},
                     {"preset", file.preset},
                     {"resolution_m", scan.resolution_m},
                     {"azimuths", scan.azimuths},
                     {"bins", scan.bins},
                     {"detections", out.count()},
                     {"config", describe(config)},
                     {"scale", config.scale},
                     {"offset", config.offset},
                     {"ms", ms}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.inputs.front() << ": " << scan.azimuths << " x " << scan.bins << " " << dtype
              << ", " << describe(config) << " on " << detector.backend().name() << ": "
              << out.count() << " detections (" << ms << " ms)\n";
  }
}

// --- several inputs --------------------------------------------------------

/// The per-scan outputs (--out-mask, ...) name one file each, so they cannot
/// serve several inputs; say so before any input is read.
void reject_per_scan_outputs(const DetectCommand& o) {
  const std::pair<const char*, const std::string*> outputs[] = {
      {"--out-mask", &o.out_mask},
      {"--out-points", &o.out_points},
      {"--out-threshold", &o.out_threshold},
      {"--out-noise", &o.out_noise}};
  for (const auto& [option, path] : outputs)
    if (!path->empty())
      throw CLI::ValidationError(std::string(option) + " needs a single INPUT (got " +
                                 std::to_string(o.inputs.size()) + ")");
}

BatchDetector make_batch(const DetectCommand& o, const DetectorConfig& config) {
  // Only the thread count is an option here; BFAR_THREADS keeps its own name.
  return with_options(FieldOptions{{"threads", "--threads"}}, [&] {
    return o.backend.empty() ? BatchDetector(config, OutputRequest{}, o.threads)
                             : BatchDetector(config, o.backend, OutputRequest{}, o.threads);
  });
}

struct ScanSummary {
  const char* dtype = "";
  std::string format, preset;
  std::size_t azimuths = 0, bins = 0, detections = 0;
};

/// Runs the scans of element type T (one batch) and fills their summaries.
template <class T>
void detect_all_of(BatchDetector& batch, const std::vector<io::AnyScan>& scans, const char* dtype,
                   std::vector<ScanSummary>& summaries) {
  std::vector<ScanView<T>> views;
  std::vector<std::size_t> input_of;  // views[k] is input input_of[k]
  for (std::size_t i = 0; i < scans.size(); ++i)
    if (const auto* scan = std::get_if<Scan<T>>(&scans[i])) {
      views.push_back(scan->view());
      input_of.push_back(i);
    }
  if (views.empty()) return;
  std::vector<Detections> outs;
  batch.detect(std::span<const ScanView<T>>(views), outs);
  for (std::size_t k = 0; k < views.size(); ++k)
    summaries[input_of[k]] = {dtype, summaries[input_of[k]].format, summaries[input_of[k]].preset,
                              views[k].azimuths, views[k].bins, outs[k].count()};
}

void run_batch(const DetectCommand& o, const DetectorConfig& config,
               const io::AnyScanOptions& read) {
  reject_per_scan_outputs(o);
  BatchDetector batch = make_batch(o, config);
  std::vector<io::AnyScan> scans;
  std::vector<ScanSummary> summaries(o.inputs.size());
  scans.reserve(o.inputs.size());
  for (const std::string& input : o.inputs) {
    io::AnyScanFile file = io::read_any_scan(input, read);
    summaries[scans.size()].format = io::to_string(file.format);
    summaries[scans.size()].preset = file.preset;
    scans.push_back(std::move(file.scan));
  }

  // Inputs may mix uint8 and float32: one batch per element type, reported in input order.
  const auto start = std::chrono::steady_clock::now();
  detect_all_of<std::uint8_t>(batch, scans, "uint8", summaries);
  detect_all_of<float>(batch, scans, "float32", summaries);
  const double ms = ms_since(start);

  const std::string backend(batch.backend().name());
  if (o.json) {
    nlohmann::json j{{"backend", backend},
                     {"threads", batch.threads()},
                     {"config", describe(config)},
                     {"scans", nlohmann::json::array()},
                     {"detections", 0},
                     {"ms", ms}};
    std::size_t total = 0;
    for (std::size_t i = 0; i < scans.size(); ++i) {
      const ScanSummary& s = summaries[i];
      j["scans"].push_back({{"input", o.inputs[i]},
                            {"dtype", s.dtype},
                            {"format", s.format},
                            {"preset", s.preset},
                            {"azimuths", s.azimuths},
                            {"bins", s.bins},
                            {"detections", s.detections}});
      total += s.detections;
    }
    j["detections"] = total;
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const ScanSummary& s = summaries[i];
    std::cout << o.inputs[i] << ": " << s.azimuths << " x " << s.bins << " " << s.dtype << ", "
              << describe(config) << " on " << backend << " (" << batch.threads()
              << " threads): " << s.detections << " detections\n";
  }
}

void run_detect(const DetectCommand& o) {
  const DetectorConfig config = to_config(o.detector);
  io::AnyScanOptions read;
  read.format = io::parse_any_scan_format(o.format);
  read.resolution_m = o.resolution;
  check_threads_option(o.threads);
  if (o.inputs.size() > 1) return run_batch(o, config, read);
  const io::AnyScanFile file = io::read_any_scan(o.inputs.front(), read);
  if (const auto* u8 = std::get_if<ScanU8>(&file.scan))
    run_on(o, config, *u8, "uint8", file);
  else
    run_on(o, config, std::get<ScanF32>(file.scan), "float32", file);
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto o = std::make_shared<DetectCommand>();
  auto* cmd = app.add_subcommand("detect",
                                 "Detect targets in one or more scans (dataset radar PNG or .npy)");
  cmd->add_option("INPUT", o->inputs, "Scan files; several run in parallel (one summary each)")
      ->required();
  cmd->add_option("--format", o->format, "auto | oxford | boreas | mulran | radiate | npy")
      ->capture_default_str();
  cmd->add_option("--resolution", o->resolution,
                  "Metres per range bin [default: the dataset preset's; npy: 0.0438]");
  cmd->add_option("--backend", o->backend, "Backend to use [default: BFAR_BACKEND or the best]");
  add_detector_options(*cmd, o->detector);
  cmd->add_option("--out-mask", o->out_mask, "Write the 0/1 uint8 mask (azimuths x bins) as .npy");
  cmd->add_option("--out-points", o->out_points, "Write the detections as CSV");
  cmd->add_option("--out-threshold", o->out_threshold, "Write the float32 threshold map as .npy");
  cmd->add_option("--out-noise", o->out_noise, "Write the float32 noise-estimate map as .npy");
  cmd->add_option("--threads", o->threads,
                  "Threads for several INPUTs [default: 0 = BFAR_THREADS or all cores]");
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->callback([o] { run_detect(*o); });
}

}  // namespace bfar::cli
