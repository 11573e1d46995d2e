// bfar show PATH --out F.png: one scan in Cartesian (bird's-eye view) with its
// detections and, with --surface, the odometry's oriented surface points and
// normals drawn over it (scan_picture.hpp), as an RGB PNG.
//
// PATH is a single scan file (read as `bfar detect` reads it) or a sequence
// folder (--scan N picks the scan, default 0). The detections are those the
// odometry of --preset would use (`bfar odometry` with the same options): the
// preset's detector, replaced by the one the detector options define when any
// of them is given (--min-range / --max-range alone keep the preset's), its
// range gate intersected with the preset's 2.5-200 m. --surface (sequence
// folders only) runs the odometry over scans 0..N and draws scan N's surface
// points (motion compensated, scan frame). Everything is computed before the
// picture is written, atomically, so a failure leaves no file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/apps/odometry_preset.hpp"
#include "bfar/apps/scan_picture.hpp"
#include "bfar/apps/sequence_options.hpp"
#include "bfar/io/any_scan.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/features.hpp"
#include "bfar/odometry/odometry.hpp"

namespace bfar::cli {
namespace {

namespace fs = std::filesystem;

struct ShowCommand {
  std::string path;
  std::string out;
  std::string format = "auto";
  std::optional<long long> scan;  ///< sequence folders: the scan index (default 0)
  std::string preset = "cfear3";
  PresetOverrideOptions overrides;
  std::string backend;
  DetectorOptions detector;
  bool surface = false;
  double range_m = 80.0;
  long long size_px = 1000;
  bool json = false;
};

/// What was drawn, for the summary.
struct Shown {
  std::string format, detector;
  std::optional<std::size_t> scan;
  std::optional<std::int64_t> stamp_us;
  std::size_t azimuths = 0, bins = 0, detections = 0;
  std::optional<std::size_t> surface_points;
  double range_m = 0.0;
};

/// --size and --range as a style (range not yet clamped to the scan).
PictureStyle style_of(const ShowCommand& o) {
  PictureStyle style;
  if (o.size_px < 0) throw ConfigError("--size", std::to_string(o.size_px), "must be positive");
  style.size_px = static_cast<std::size_t>(o.size_px);
  style.range_m = o.range_m;
  const auto option_of = [](const std::string& field) {
    return std::string(field == "size_px" ? "--size" : "--range");
  };
  with_options(option_of, [&] { validate(style); });
  return style;
}

/// The odometry config of --preset for `format` with the command's detector.
odometry::OdometryConfig config_for(const ShowCommand& o, io::DatasetFormat format,
                                    const std::optional<DetectorConfig>& detector) {
  return with_options(option_for_field, [&] {
    odometry::OdometryConfig config = odometry_config_for(o.preset, o.overrides, format);
    config.features.backend = o.backend;
    if (detector) config.features.detector = *detector;
    odometry::validate(config.features);  // the rest: odometry_config_for
    return config;
  });
}

template <class T>
Detections detect(const odometry::OdometryConfig& config, const ScanView<T>& scan) {
  const DetectorConfig d = odometry::detector_config(config.features);
  const std::string& backend = config.features.backend;
  Detector detector = backend.empty() ? Detector(d) : Detector(d, backend);
  Detections out;
  detector.detect(scan, out);
  return out;
}

template <class T>
RgbImage picture(const ScanView<T>& scan, const Detections& detections,
                 const std::vector<odometry::SurfacePoint>* surface, PictureStyle style,
                 Shown& shown) {
  style.range_m = std::min(style.range_m, scan_max_range(scan));
  RgbImage image = draw_scan(scan, style);
  draw_detections(image, scan, detections, style);
  if (surface != nullptr) draw_surface_points(image, *surface, style);
  draw_sensor(image, style);
  shown.range_m = style.range_m;
  shown.azimuths = scan.azimuths;
  shown.bins = scan.bins;
  shown.detections = detections.count();
  return image;
}

RgbImage show_sequence(const ShowCommand& o, const std::optional<DetectorConfig>& detector,
                       const PictureStyle& style, Shown& shown) {
  const io::Sequence seq = open_sequence(o.path, sequence_options(o.format));
  const long long index = o.scan.value_or(0);
  if (index < 0 || static_cast<std::size_t>(index) >= seq.size())
    throw ConfigError("--scan", std::to_string(index),
                      "the sequence has " + std::to_string(seq.size()) + " scans (0.." +
                          std::to_string(seq.size() - 1) + ")");
  const auto n = static_cast<std::size_t>(index);
  const odometry::OdometryConfig config = config_for(o, seq.format(), detector);
  shown.format = io::to_string(seq.format());
  shown.detector = describe(odometry::detector_config(config.features));
  shown.scan = n;
  shown.stamp_us = seq.stamp_us(n);
  if (!o.surface) {
    const io::SequenceScan s = seq.read(n);
    return picture(s.scan.view(), detect(config, s.scan.view()), nullptr, style, shown);
  }
  // The odometry over scans 0..n; scan n's detections come from the same extractor.
  odometry::FeatureExtractor extractor(config.features);
  odometry::Odometry odometry(config);
  odometry::FrameFeatures features;
  io::SequenceScan s;
  for (std::size_t i = 0; i <= n; ++i) {
    s = seq.read(i);
    extractor.extract(s.scan.view(), s.stamp_us, features);
    odometry.process(features);
  }
  const std::vector<odometry::SurfacePoint>& surface = odometry.last_surface_points();
  shown.surface_points = surface.size();
  return picture(s.scan.view(), extractor.detections(), &surface, style, shown);
}

io::DatasetFormat dataset_of(io::AnyScanFormat format) {
  switch (format) {
    case io::AnyScanFormat::boreas:
      return io::DatasetFormat::boreas;
    case io::AnyScanFormat::mulran:
      return io::DatasetFormat::mulran;
    case io::AnyScanFormat::radiate:
      return io::DatasetFormat::radiate;
    default:  // oxford, npy
      return io::DatasetFormat::oxford;
  }
}

RgbImage show_file(const ShowCommand& o, const std::optional<DetectorConfig>& detector,
                   const PictureStyle& style, Shown& shown) {
  if (o.surface)
    throw ConfigError("--surface", o.path,
                      "needs a sequence folder (the odometry runs over scans 0..N); this is a "
                      "single scan file");
  if (o.scan)
    throw ConfigError("--scan", std::to_string(*o.scan),
                      "picks a scan of a sequence folder; " + o.path + " is a single scan file");
  io::AnyScanOptions read;
  read.format = with_option("--format", [&] { return io::parse_any_scan_format(o.format); });
  const io::AnyScanFile file = io::read_any_scan(o.path, read);
  const odometry::OdometryConfig config = config_for(o, dataset_of(file.format), detector);
  shown.format = io::to_string(file.format);
  shown.detector = describe(odometry::detector_config(config.features));
  return std::visit(
      [&](const auto& scan) {
        // A file has no stamp of its own: the first azimuth's, when it has one.
        const auto& ts = scan.timestamps_us;
        if (std::any_of(ts.begin(), ts.end(), [](std::int64_t t) { return t != 0; }))
          shown.stamp_us = ts.front();
        return picture(scan.view(), detect(config, scan.view()), nullptr, style, shown);
      },
      file.scan);
}

nlohmann::json or_null(const auto& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

void run_show(const ShowCommand& o, const CLI::App& sub) {
  const PictureStyle style = style_of(o);
  const std::optional<DetectorConfig> detector = custom_detector(sub, o.detector);
  if (!fs::exists(o.path)) throw IoError(o.path, "does not exist");
  Shown shown;
  const RgbImage image = fs::is_directory(o.path) ? show_sequence(o, detector, style, shown)
                                                  : show_file(o, detector, style, shown);
  write_picture_png(o.out, image);
  if (o.json) {
    nlohmann::json j{{"out", o.out},
                     {"path", o.path},
                     {"format", shown.format},
                     {"scan", or_null(shown.scan)},
                     {"stamp_us", or_null(shown.stamp_us)},
                     {"azimuths", shown.azimuths},
                     {"bins", shown.bins},
                     {"detector", shown.detector},
                     {"detections", shown.detections},
                     {"surface_points", or_null(shown.surface_points)},
                     {"size", image.width},
                     {"range_m", shown.range_m}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << o.out << ": " << o.path;
  if (shown.scan) std::cout << " scan " << *shown.scan;
  std::cout << " (" << shown.format << "), " << shown.detections << " detections";
  if (shown.surface_points) std::cout << ", " << *shown.surface_points << " surface points";
  std::cout << ", " << image.width << " px over +-" << shown.range_m << " m\n";
}

}  // namespace

void add_show_command(CLI::App& app) {
  auto o = std::make_shared<ShowCommand>();
  CLI::App* sub = app.add_subcommand(
      "show", "Draw a scan in Cartesian with its detections (and surface points) to a PNG");
  sub->add_option("PATH", o->path, "A scan file or a sequence folder")->required();
  sub->add_option("--out", o->out, "The PNG to write (RGB)")->required();
  sub->add_option("--format", o->format, "auto | oxford | boreas | mulran | radiate | npy")
      ->capture_default_str();
  sub->add_option("--scan", o->scan, "Sequence folder: the scan to draw [default: 0]");
  sub->add_option("--preset", o->preset,
                  "Odometry preset whose detector (and surface points) are drawn: cfear1, cfear2 "
                  "or cfear3")
      ->capture_default_str();
  sub->add_option("--backend", o->backend, "Detector backend [default: BFAR_BACKEND or the best]");
  add_preset_override_options(*sub, o->overrides);
  add_detector_options(*sub, o->detector, DetectorDefaults::preset);
  sub->add_flag("--surface", o->surface,
                "Sequence folder: run the odometry over scans 0..N and draw scan N's oriented "
                "surface points and normals");
  sub->add_option("--range", o->range_m,
                  "Half the picture's width in metres (at most the scan's range)")
      ->capture_default_str();
  sub->add_option("--size", o->size_px, "Picture width and height in pixels")
      ->capture_default_str();
  sub->add_flag("--json", o->json, "Print a JSON summary");
  sub->callback([o, sub] { run_show(*o, *sub); });
}

}  // namespace bfar::cli
