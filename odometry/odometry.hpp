// Odometry: the sequential half of the CFEAR-style pipeline (docs/architecture.md, *Data flow*).
//
//   bfar::odometry::Odometry odo(bfar::odometry::preset("cfear3"));
//   for (scan, stamp) in sequence:
//     const auto step = odo.process(scan.view(), stamp);   // detect + process
//     step.pose;      // T_{world<-i}, world = the first scan's frame
//     step.relative;  // T_{i-1<-i}, x > 0 driving forward
//
// To run detection ahead on other threads, give each thread its own
// FeatureExtractor (features.hpp) with the same config and feed the
// FrameFeatures to process() in scan order: the results are identical to
// process(scan, stamp), whatever the thread count.
//
// process(features), per scan i with reference instant t_i, the sweep's
// middle (FrameFeatures::reference_us, features.hpp; dt = t_i - t_{i-1}):
//  1. prediction  T_pred = T_{world<-i-1} exp(dt xi)   (constant velocity xi)
//  2. motion compensation of the points with xi (motion_compensation.hpp)
//  3. oriented surface points (surface_points.hpp)
//  4. registration against the keyframe window from T_pred (registration.hpp);
//     while the velocity is unknown (the first registration), from several
//     forward motions, keeping the best; then both that scan and the first
//     keyframe are compensated with the velocity found and registered again
//  5. on success: T_{world<-i} = the registered pose and
//     xi = log(T_{world<-i-1}^-1 T_{world<-i}) / dt; a keyframe is added
//     when the pose is keyframe_distance_m / keyframe_angle_deg away from
//     the last keyframe (or there is none yet), with the scan's surface
//     points, or with points of its own on the keyframe grid
//     (SurfaceSettings::keyframe_resample_factor);
//     on failure (too few surface points or correspondences, no
//     convergence, solver failure, NaN): T_{world<-i} = T_pred, flagged
//     `degenerate`, xi and the keyframes unchanged, so the next good scan
//     registers from the prediction and the pipeline recovers.
// A scan flagged by its faults (scan_faults.hpp: blank, saturated, mostly
// invalid, azimuths out of order, or a duplicate of the previous scan) is
// registered once from T_pred for its diagnostics, but the result is not
// used: its pose is T_pred, flagged `degenerate`, with `faults` saying why;
// it never becomes a keyframe and leaves xi unchanged, so the next good scan
// registers from the prediction as after any failure.
// The first scan defines the world frame (identity pose) and becomes the
// first keyframe when it has at least min_surface_points surface points.
// Until a keyframe exists, each scan's pose is the prediction (status
// no_keyframes); one with too few surface points is flagged degenerate, the
// first with enough becomes the keyframe. Poses and velocities are always
// finite.
//
// Contract:
// - Errors: the constructor throws ConfigError for an invalid config.
//   process() throws InputError when the stamp is not after the previous
//   scan's, plus what FeatureExtractor::extract throws (process(scan)); the
//   state is unchanged after an exception.
// - Allocation: buffers are reused from scan to scan.
// - Threads: an Odometry is not thread-safe (one per sequence).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/features.hpp"
#include "bfar/odometry/keyframes.hpp"
#include "bfar/odometry/registration.hpp"
#include "bfar/odometry/scan_faults.hpp"
#include "bfar/odometry/se2.hpp"
#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

/// Wall time of each stage of one scan, in milliseconds.
struct StageTimings {
  double detect_ms = 0.0;       ///< detector (from the FrameFeatures)
  double points_ms = 0.0;       ///< detections to Cartesian points (likewise)
  double motion_comp_ms = 0.0;
  double surface_ms = 0.0;
  double registration_ms = 0.0;  ///< association + solve, all rounds
  double total_ms = 0.0;         ///< all of the above plus bookkeeping

  /// Sums and means over scans (run reports, benchmarks).
  StageTimings& operator+=(const StageTimings& o) noexcept {
    detect_ms += o.detect_ms;
    points_ms += o.points_ms;
    motion_comp_ms += o.motion_comp_ms;
    surface_ms += o.surface_ms;
    registration_ms += o.registration_ms;
    total_ms += o.total_ms;
    return *this;
  }
  StageTimings operator/(double n) const noexcept {
    return {detect_ms / n,  points_ms / n,       motion_comp_ms / n,
            surface_ms / n, registration_ms / n, total_ms / n};
  }
};

struct OdometryStep {
  std::size_t index = 0;       ///< 0 for the first scan processed
  std::int64_t stamp_us = 0;      ///< the dataset's stamp (the scan's key)
  std::int64_t reference_us = 0;  ///< the instant pose refers to: the sweep's middle
  io::Pose2 pose;              ///< T_{world<-i} at reference_us
  io::Pose2 relative;          ///< T_{i-1<-i} (identity for the first scan)
  Twist2 velocity;             ///< the estimate after this scan
  /// No registration result was used: pose is the constant-velocity prediction.
  bool degenerate = false;
  bool keyframe = false;       ///< this scan became a keyframe
  /// What is wrong with the scan (none set: nothing found); any() implies degenerate.
  ScanFaults faults;
  RegistrationResult registration;  ///< diagnostics (status no_keyframes on the first scan)
  std::size_t points = 0;          ///< points after the range filter
  std::size_t surface_points = 0;
  StageTimings timings;
};

class Odometry {
 public:
  explicit Odometry(const OdometryConfig& config = {});

  /// Processes one scan's features (see the file comment).
  OdometryStep process(const FrameFeatures& features);
  /// Detects on `scan` with this Odometry's own FeatureExtractor, then
  /// process(features). `stamp_us` is the time the pose refers to.
  OdometryStep process(const ScanViewU8& scan, std::int64_t stamp_us);
  OdometryStep process(const ScanViewF32& scan, std::int64_t stamp_us);

  /// Back to the state before the first scan (keeps buffers).
  void reset() noexcept;
  /// Seeds the constant-velocity model (e.g. from wheel odometry or a known
  /// start speed) for the next prediction and motion compensation. Throws
  /// InputError for a non-finite twist.
  void set_velocity(const Twist2& velocity);

  const OdometryConfig& config() const noexcept { return config_; }
  std::size_t scans() const noexcept { return scans_; }
  const io::Pose2& pose() const noexcept { return pose_; }
  const Twist2& velocity() const noexcept { return velocity_; }
  const KeyframeWindow& keyframes() const noexcept { return keyframes_; }
  /// Surface points of the last scan (scan frame, motion compensated).
  const std::vector<SurfacePoint>& last_surface_points() const noexcept { return surface_; }

 private:
  template <class T>
  OdometryStep process_scan(const ScanView<T>& scan, std::int64_t stamp_us);
  void check_stamp(std::int64_t stamp_us) const;
  void check_reference(std::int64_t reference_us) const;
  /// Step 5: pose (registered or predicted), velocity, keyframe, state.
  void accept(OdometryStep& step, const FrameFeatures& features, const io::Pose2& prediction,
              double dt);
  RegistrationResult startup_align(const io::Pose2& prediction, double dt);
  bool needs_startup_deskew(const OdometryStep& step, const FrameFeatures& features) const noexcept;
  void startup_deskew(OdometryStep& step, const FrameFeatures& features, double dt);
  /// The surface points the scan in compensated_ joins the keyframe window
  /// with: surface_, or those of the keyframe grid (keyframe_surface_).
  std::span<const SurfacePoint> keyframe_points(OdometryStep& step);

  OdometryConfig config_;                      // each stage reads its own settings of it
  std::optional<FeatureExtractor> extractor_;  // made on first process(scan)
  FrameFeatures features_;
  std::vector<RadarPoint> compensated_;
  SurfaceExtractor surface_extractor_;
  std::vector<SurfacePoint> surface_;
  Registration registration_;
  KeyframeWindow keyframes_;

  std::size_t scans_ = 0;
  std::int64_t last_stamp_us_ = 0;
  std::int64_t last_reference_us_ = 0;
  std::uint64_t last_content_hash_ = 0;  // the previous scan's, for ScanFaults::duplicate
  io::Pose2 pose_;
  Twist2 velocity_;
  /// False until a registration (or set_velocity) gave a velocity.
  bool velocity_known_ = false;
  /// The first keyframe's features while the velocity is unknown, and the
  /// start-up de-skew's scratch (odometry.cpp).
  FrameFeatures startup_features_;
  std::vector<SurfacePoint> startup_surface_, startup_scan_surface_;
  std::vector<RadarPoint> startup_compensated_;  // a start-up round's clouds, until it succeeds
  std::vector<SurfacePoint> keyframe_surface_;  // a keyframe's own points (keyframe_resample_factor)
  KeyframeWindow startup_window_;
};

}  // namespace bfar::odometry
