// Per-scan features: detection through the one detector API, then polar to
// Cartesian points in the scan's own frame, each tagged with the time offset
// of its azimuth from the scan stamp. This is the part of the pipeline that
// may run ahead on other threads (one FeatureExtractor per thread); the
// sequential part is Odometry::process (odometry.hpp).
//
// Geometry: the point of bin b at azimuth a has range scan.range_of_bin(b)
// (the bin centre) and angle theta = scan.angles_rad[a] (evenly spaced
// 2 pi a / azimuths when the view has no angles; negated with
// settings.reverse_sweep), at (range cos theta, range sin theta). Points
// outside [min_range_m, max_range_m] are dropped; azimuths flagged invalid
// give none (the detector skips them).
//
// Timing. The pose of a scan refers to its reference instant reference_us:
// the middle of the sweep, halfway between the first and the last azimuth's
// time, whatever instant the dataset's own stamp denotes (Oxford: the first
// azimuth; Boreas: the middle; MulRan, RADIATE: the end; io/dataset_preset.hpp).
// Why the middle: motion compensation uses the current velocity estimate,
// and an error dv in it moves each point by dv * azimuth_dt. Referenced to the
// first azimuth (offsets 0 .. T) the whole cloud shifts by dv T / 2 on average,
// registration turns that shift into a pose error, the pose error into the
// next velocity error, and the loop oscillates (an alternating over/under-
// estimate on the real Oxford clip: 12-33 % per pair). Referenced to the
// middle (offsets -T/2 .. T/2) the same error only stretches the cloud
// symmetrically, which registration does not turn into a translation. It is
// also the instant Oxford's ground truth refers to (radar_odometry.csv's
// source_timestamp is the scan stamp plus half the sweep).
// The per-azimuth times are those of the view. Recorded Navtech stamps are
// host arrival times: bursts of ~16 azimuths within 2-3 ms, then a pause of
// ~8 ms (Oxford), i.e. up to +-5 ms off the true beam time, while the antenna
// turns at a constant rate. With fit_azimuth_times (the default) they are
// replaced by their least-squares line in the azimuth index before use.
// azimuth_dt_s[a] = (time_a - reference_us) * 1e-6. A view without
// timestamps, or whose timestamps are all equal (writers store 0 for
// "unknown"), is untimed: reference_us = stamp_us, every offset is 0 and no
// motion compensation will be applied.
//
// Contract:
// - Deterministic: the same scan, stamp and settings give the same features
//   on every thread and backend (the detector's detections are identical
//   across backends for uint8 scans); points are ordered by azimuth, then bin.
// - Errors: FeatureExtractor's constructor throws ConfigError (invalid
//   settings) or BackendError (unknown / unsupported backend). extract()
//   throws InputError for an inconsistent view (see validate_view), a
//   non-finite float cell, or an azimuth timestamp more than
//   kMaxAzimuthOffsetUs from stamp_us (naming the azimuth and the values).
//   On an exception `out` is left cleared.
// - Allocation: none once `out` and the extractor have seen a scan of the
//   same size with as many detections.
// - Threads: a FeatureExtractor is not thread-safe (it owns a Detector);
//   use one per thread. features_from_detections is pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bfar/core/detections.hpp"
#include "bfar/detector/detector.hpp"
#include "bfar/core/scan.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/scan_faults.hpp"

namespace bfar::odometry {

/// Largest accepted |azimuth timestamp - scan stamp|: one second, four
/// full turns of a 4 Hz sensor.
inline constexpr std::int64_t kMaxAzimuthOffsetUs = 1'000'000;

/// One detection as a point in the scan frame (at its measurement time).
struct RadarPoint {
  double x = 0.0;  ///< m
  double y = 0.0;  ///< m
  float intensity = 0.0f;     ///< the detection's stored value
  std::uint32_t azimuth = 0;  ///< row of the scan it came from
};

struct FrameFeatures {
  std::int64_t stamp_us = 0;      ///< the dataset's stamp of the scan (its key)
  std::int64_t reference_us = 0;  ///< the instant the pose refers to: the sweep's middle
  bool timed = false;             ///< per-azimuth timestamps were available
  std::vector<double> azimuth_dt_s;  ///< per azimuth: its time minus reference_us, s
  std::vector<RadarPoint> points;    ///< ordered by azimuth, then bin
  std::size_t detections = 0;        ///< detections before the range filter
  double detect_ms = 0.0;  ///< time spent in the detector (0 if detections were given)
  double points_ms = 0.0;  ///< time spent making points
  /// What find_scan_faults found (scan_faults.hpp; duplicate is left to Odometry).
  ScanFaults faults;
  std::uint64_t content_hash = 0;  ///< of the scan's cells, for the duplicate check (0: none)

  /// Empties everything, keeping capacity.
  void clear() noexcept;
};

/// Turns `detections` of `scan` into `out` (see the file comment). Throws
/// InputError for a timestamp too far from `stamp_us` or detections that do
/// not belong to the scan's shape. Allocation-free once `out` is warm.
template <class T>
void features_from_detections(const ScanView<T>& scan, const Detections& detections,
                              std::int64_t stamp_us, const FeatureSettings& settings,
                              FrameFeatures& out);

class FeatureExtractor {
 public:
  /// Validates `settings` and builds its detector (detector_config(settings))
  /// on settings.backend, or the active backend when that is empty.
  explicit FeatureExtractor(const FeatureSettings& settings);

  /// Detects on `scan` and fills `out`; `stamp_us` is the scan's time.
  void extract(const ScanViewU8& scan, std::int64_t stamp_us, FrameFeatures& out);
  void extract(const ScanViewF32& scan, std::int64_t stamp_us, FrameFeatures& out);

  const FeatureSettings& settings() const noexcept { return settings_; }
  const Detector& detector() const noexcept { return detector_; }
  /// The detections of the last extract() call.
  const Detections& detections() const noexcept { return detections_; }

 private:
  template <class T>
  void run(const ScanView<T>& scan, std::int64_t stamp_us, FrameFeatures& out);

  FeatureSettings settings_;
  Detector detector_;
  Detections detections_;
};

}  // namespace bfar::odometry
