#include "bfar/odometry/features.hpp"

#include <chrono>
#include <cmath>
#include <span>
#include <utility>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/detector/registry.hpp"

namespace bfar::odometry {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Least-squares line through the azimuth times, t(a) = t_mid + slope (a - m),
// m = (n - 1) / 2; returns {t_mid, slope} in us and us per azimuth. Sums are
// taken relative to the first stamp, so doubles hold them exactly enough.
std::pair<double, double> fit_azimuth_line(std::span<const std::int64_t> ts) {
  const double n = static_cast<double>(ts.size());
  const double m = (n - 1.0) / 2.0;
  double mean = 0.0, sxy = 0.0, sxx = 0.0;
  for (std::size_t a = 0; a < ts.size(); ++a) mean += static_cast<double>(ts[a] - ts[0]);
  mean /= n;
  for (std::size_t a = 0; a < ts.size(); ++a) {
    const double x = static_cast<double>(a) - m;
    sxy += x * (static_cast<double>(ts[a] - ts[0]) - mean);
    sxx += x * x;
  }
  return {static_cast<double>(ts[0]) + mean, sxy / sxx};
}

// Reference instant and per-azimuth offsets (see the file comment); `timed`
// false when the view carries no usable timing (no timestamps, or all equal).
template <class T>
void fill_offsets(const ScanView<T>& scan, std::int64_t stamp_us, bool fit_times,
                  FrameFeatures& out) {
  out.azimuth_dt_s.assign(scan.azimuths, 0.0);
  out.timed = false;
  out.reference_us = stamp_us;
  const auto& ts = scan.timestamps_us;
  if (ts.empty()) return;
  bool all_equal = true;
  for (std::size_t a = 1; a < ts.size() && all_equal; ++a) all_equal = ts[a] == ts[0];
  if (all_equal) return;
  for (std::size_t a = 0; a < ts.size(); ++a) {
    const std::int64_t offset = ts[a] - stamp_us;
    if (offset > kMaxAzimuthOffsetUs || offset < -kMaxAzimuthOffsetUs) {
      throw InputError("azimuth " + std::to_string(a) + ": timestamp_us " +
                       std::to_string(ts[a]) + " is more than " +
                       std::to_string(kMaxAzimuthOffsetUs) + " us from the scan stamp " +
                       std::to_string(stamp_us));
    }
  }
  if (fit_times) {
    const auto [mid, slope] = fit_azimuth_line(ts);
    out.reference_us = std::llround(mid);
    const double m = (static_cast<double>(ts.size()) - 1.0) / 2.0;
    const double shift = mid - static_cast<double>(out.reference_us);
    for (std::size_t a = 0; a < ts.size(); ++a)
      out.azimuth_dt_s[a] = (shift + slope * (static_cast<double>(a) - m)) * 1e-6;
  } else {
    out.reference_us = ts.front() + (ts.back() - ts.front()) / 2;
    for (std::size_t a = 0; a < ts.size(); ++a)
      out.azimuth_dt_s[a] = static_cast<double>(ts[a] - out.reference_us) * 1e-6;
  }
  out.timed = true;
}

}  // namespace

void FrameFeatures::clear() noexcept {
  stamp_us = 0;
  reference_us = 0;
  timed = false;
  azimuth_dt_s.clear();
  points.clear();
  detections = 0;
  detect_ms = 0.0;
  points_ms = 0.0;
  faults = {};
  content_hash = 0;
}

template <class T>
void features_from_detections(const ScanView<T>& scan, const Detections& detections,
                              std::int64_t stamp_us, const FeatureSettings& settings,
                              FrameFeatures& out) {
  const auto start = Clock::now();
  out.clear();
  if (detections.azimuths != scan.azimuths || detections.bins != scan.bins) {
    throw InputError("detections are of a " + std::to_string(detections.azimuths) + " x " +
                     std::to_string(detections.bins) + " scan, the scan is " +
                     std::to_string(scan.azimuths) + " x " + std::to_string(scan.bins));
  }
  try {
    fill_offsets(scan, stamp_us, settings.fit_azimuth_times, out);
  } catch (...) {
    out.clear();
    throw;
  }
  out.stamp_us = stamp_us;
  out.faults = find_scan_faults(scan, out.content_hash);
  out.detections = detections.count();
  out.points.reserve(detections.count());
  const double sign = settings.reverse_sweep ? -1.0 : 1.0;
  std::size_t current = scan.azimuths;  // no azimuth yet
  double c = 1.0, s = 0.0;
  for (const Detection& d : detections.points) {
    if (d.azimuth >= scan.azimuths || d.bin >= scan.bins) {
      out.clear();
      throw InputError("detection at azimuth " + std::to_string(d.azimuth) + ", bin " +
                       std::to_string(d.bin) + " lies outside the scan");
    }
    const double range = scan.range_of_bin(d.bin);
    if (range < settings.min_range_m || range > settings.max_range_m) continue;
    if (d.azimuth != current) {
      current = d.azimuth;
      const double angle = scan.angles_rad.empty()
                               ? evenly_spaced_angle(current, scan.azimuths)
                               : scan.angles_rad[current];
      c = std::cos(sign * angle);
      s = std::sin(sign * angle);
    }
    out.points.push_back({range * c, range * s, d.value, d.azimuth});
  }
  out.points_ms = ms_since(start);
}

template void features_from_detections(const ScanViewU8&, const Detections&, std::int64_t,
                                       const FeatureSettings&, FrameFeatures&);
template void features_from_detections(const ScanViewF32&, const Detections&, std::int64_t,
                                       const FeatureSettings&, FrameFeatures&);

namespace {

const FeatureSettings& validated(const FeatureSettings& settings) {
  validate(settings);
  return settings;
}

Detector make_detector(const FeatureSettings& settings) {
  return settings.backend.empty() ? Detector(detector_config(settings))
                                  : Detector(detector_config(settings), settings.backend);
}

}  // namespace

FeatureExtractor::FeatureExtractor(const FeatureSettings& settings)
    : settings_(validated(settings)), detector_(make_detector(settings_)) {}

template <class T>
void FeatureExtractor::run(const ScanView<T>& scan, std::int64_t stamp_us, FrameFeatures& out) {
  const auto start = Clock::now();
  try {
    detector_.detect(scan, detections_);
  } catch (...) {
    out.clear();
    throw;
  }
  const double detect_ms = ms_since(start);
  features_from_detections(scan, detections_, stamp_us, settings_, out);
  out.detect_ms = detect_ms;
}

void FeatureExtractor::extract(const ScanViewU8& scan, std::int64_t stamp_us,
                               FrameFeatures& out) {
  run(scan, stamp_us, out);
}

void FeatureExtractor::extract(const ScanViewF32& scan, std::int64_t stamp_us,
                               FrameFeatures& out) {
  run(scan, stamp_us, out);
}

}  // namespace bfar::odometry
