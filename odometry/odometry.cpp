#include "bfar/odometry/odometry.hpp"

#include <chrono>
#include <cmath>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/odometry/motion_compensation.hpp"

namespace bfar::odometry {

namespace {

using Clock = std::chrono::steady_clock;

// Stage stopwatch: lap() returns the ms since the previous lap.
class Laps {
 public:
  double lap() {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }
  double total() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - start_).count();
  }

 private:
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
};

const OdometryConfig& validated(const OdometryConfig& config) {
  validate(config);
  return config;
}

bool finite(const io::Pose2& p) noexcept {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

bool finite(const Twist2& v) noexcept {
  return std::isfinite(v.vx) && std::isfinite(v.vy) && std::isfinite(v.omega);
}

}  // namespace

Odometry::Odometry(const OdometryConfig& config)
    : config_(validated(config)),
      // Keyframes are indexed with cells of the association distance: a
      // fine round's association reaches one cell around.
      keyframes_(static_cast<std::size_t>(config_.keyframes.window_size),
                 config_.registration.association_distance_m),
      startup_window_(1, config_.registration.association_distance_m) {}

void Odometry::reset() noexcept {
  keyframes_.clear();
  scans_ = 0;
  last_stamp_us_ = 0;
  last_reference_us_ = 0;
  last_content_hash_ = 0;
  pose_ = io::Pose2::identity();
  velocity_ = {};
  velocity_known_ = false;
  startup_features_.clear();
}

void Odometry::check_stamp(std::int64_t stamp_us) const {
  if (scans_ > 0 && stamp_us <= last_stamp_us_) {
    throw InputError("stamp_us " + std::to_string(stamp_us) +
                     " is not after the previous scan's " + std::to_string(last_stamp_us_));
  }
}

void Odometry::check_reference(std::int64_t reference_us) const {
  if (scans_ > 0 && reference_us <= last_reference_us_) {
    throw InputError("the sweep's middle " + std::to_string(reference_us) +
                     " us (from the azimuth timestamps) is not after the previous scan's " +
                     std::to_string(last_reference_us_) + " us");
  }
}

void Odometry::set_velocity(const Twist2& velocity) {
  if (!finite(velocity)) {
    throw InputError("velocity (" + number_text(velocity.vx) + ", " + number_text(velocity.vy) +
                     ", " + number_text(velocity.omega) + ") is not finite");
  }
  velocity_ = velocity;
  velocity_known_ = true;
}

OdometryStep Odometry::process(const FrameFeatures& features) {
  check_stamp(features.stamp_us);
  check_reference(features.reference_us);
  Laps laps;
  OdometryStep step;
  step.index = scans_;
  step.stamp_us = features.stamp_us;
  step.reference_us = features.reference_us;
  step.points = features.points.size();
  step.timings.detect_ms = features.detect_ms;
  step.timings.points_ms = features.points_ms;
  step.faults = features.faults;
  // Hand-made features carry no hash (0): no duplicate check for them.
  step.faults.duplicate =
      scans_ > 0 && features.content_hash != 0 && features.content_hash == last_content_hash_;

  // 1. Constant-velocity prediction from the last pose.
  // Poses and the velocity refer to each sweep's middle (features.hpp).
  const double dt =
      scans_ > 0 ? static_cast<double>(features.reference_us - last_reference_us_) * 1e-6 : 0.0;
  const io::Pose2 prediction = scans_ > 0 ? pose_ * exp_twist(velocity_, dt) : io::Pose2{};

  // 2. Motion compensation with the current velocity estimate.
  if (config_.features.motion_compensation) {
    compensate_motion(features, velocity_, compensated_);
  } else {
    compensated_.assign(features.points.begin(), features.points.end());
  }
  step.timings.motion_comp_ms = laps.lap();

  // 3. Oriented surface points.
  surface_extractor_.extract(compensated_, config_.surface, surface_);
  step.surface_points = surface_.size();
  step.timings.surface_ms = laps.lap();

  // 4. Registration against the keyframe window, from the prediction.
  // A flagged scan is registered once from the prediction, for its
  // diagnostics only (accept() does not use the result).
  if (keyframes_.empty()) {
    step.registration.pose = prediction;
    step.registration.status = RegistrationStatus::no_keyframes;
  } else if (!velocity_known_ && !step.faults.any()) {
    step.registration = startup_align(prediction, dt);
  } else {
    step.registration = registration_.align(surface_, keyframes_, prediction, config_.registration);
  }
  if (needs_startup_deskew(step, features)) startup_deskew(step, features, dt);
  step.timings.registration_ms = laps.lap();

  // 5. Pose, velocity and keyframes.
  accept(step, features, prediction, dt);
  step.timings.total_ms = step.timings.detect_ms + step.timings.points_ms + laps.total();
  return step;
}

// The first registration starts from an unknown velocity: the prediction is
// the previous pose, while the vehicle may have moved metres. From there a
// street's repetitive structure (parked cars, lamp posts) can capture the
// solver 0.9 m off (a simulated urban start at 8 m/s), and the velocity made
// of that miss then spoils the following scans. So the first registration
// starts from several forward motions, 0 to 30 m/s and 5 m/s back, and keeps
// the result with the most inliers (ties: the lower cost).
RegistrationResult Odometry::startup_align(const io::Pose2& prediction, double dt) {
  constexpr double kSpeedsMps[] = {0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, -5.0};
  RegistrationResult best;
  bool have = false;
  for (const double speed : kSpeedsMps) {
    const io::Pose2 guess = prediction * io::Pose2{speed * dt, 0.0, 0.0};
    RegistrationResult r = registration_.align(surface_, keyframes_, guess, config_.registration);
    const bool better =
        !have || (r.converged && !best.converged) ||
        (r.converged == best.converged &&
         (r.inliers > best.inliers || (r.inliers == best.inliers && r.final_cost < best.final_cost)));
    if (better) {
      best = r;
      have = true;
    }
  }
  return best;
}

bool Odometry::needs_startup_deskew(const OdometryStep& step,
                                    const FrameFeatures& features) const noexcept {
  return !velocity_known_ && !step.faults.any() && config_.features.motion_compensation &&
         features.timed &&
         startup_features_.timed && keyframes_.size() == 1 && step.registration.converged &&
         finite(step.registration.pose);
}

// Start-up from an unknown velocity. The first keyframe and the first
// registered scan were compensated with the zero velocity the pipeline
// starts from; at 9 m/s that leaves each cloud skewed by up to 1.1 m at its
// ends, differently for the two scans, and the next scan - compensated with
// the first estimate - then registers against a keyframe that was not (a
// 0.34 m miss on the second pair of the real Oxford clip). So once the first
// registration gives a velocity, both clouds are compensated with it, the
// keyframe is rebuilt and the scan registered again, kStartupRounds times.
void Odometry::startup_deskew(OdometryStep& step, const FrameFeatures& features, double dt) {
  constexpr int kStartupRounds = 2;
  const Keyframe& first = keyframes_.latest();
  const std::size_t first_index = first.scan_index;
  const std::int64_t first_stamp = first.stamp_us;
  const io::Pose2 first_pose = first.pose;
  for (int round = 0; round < kStartupRounds; ++round) {
    const Twist2 velocity = log_twist(io::between(first_pose, step.registration.pose), dt);
    if (!finite(velocity)) return;
    // Both clouds into the scratch buffer: compensated_ keeps the scan's
    // points that surface_ was made of until a round succeeds (accept() may
    // extract the keyframe's own points from them).
    compensate_motion(startup_features_, velocity, startup_compensated_);
    surface_extractor_.extract(startup_compensated_, keyframe_surface_settings(config_.surface),
                               startup_surface_);
    compensate_motion(features, velocity, startup_compensated_);
    surface_extractor_.extract(startup_compensated_, config_.surface, startup_scan_surface_);
    const auto min_points = static_cast<std::size_t>(config_.registration.min_surface_points);
    if (startup_surface_.size() < min_points || startup_scan_surface_.size() < min_points) return;
    startup_window_.clear();
    startup_window_.add(first_index, first_stamp, first_pose, startup_surface_);
    const RegistrationResult again = registration_.align(
        startup_scan_surface_, startup_window_, step.registration.pose, config_.registration);
    if (!again.converged || !finite(again.pose)) return;
    step.registration = again;
    keyframes_.clear();
    keyframes_.add(first_index, first_stamp, first_pose, startup_surface_);
    surface_.swap(startup_scan_surface_);
    compensated_.swap(startup_compensated_);
    step.surface_points = surface_.size();
  }
}

std::span<const SurfacePoint> Odometry::keyframe_points(OdometryStep& step) {
  if (!keyframes_resampled(config_.surface)) return surface_;
  Laps laps;
  surface_extractor_.extract(compensated_, keyframe_surface_settings(config_.surface),
                             keyframe_surface_);
  step.timings.surface_ms += laps.lap();
  return keyframe_surface_;
}

void Odometry::accept(OdometryStep& step, const FrameFeatures& features,
                      const io::Pose2& prediction, double dt) {
  const bool registered =
      !step.faults.any() && step.registration.converged && finite(step.registration.pose);
  const bool enough =
      surface_.size() >= static_cast<std::size_t>(config_.registration.min_surface_points);
  const bool first_keyframe = keyframes_.empty() && enough && !step.faults.any();
  step.pose = registered ? step.registration.pose : prediction;
  step.degenerate = !registered && !first_keyframe;
  step.relative = scans_ > 0 ? io::between(pose_, step.pose) : io::Pose2{};
  if (registered && dt > 0.0) {
    const Twist2 estimate = log_twist(step.relative, dt);
    if (finite(estimate)) {
      velocity_ = estimate;
      velocity_known_ = true;
    }
  }
  if (first_keyframe || (registered && enough &&
                         keyframe_due(keyframes_.latest().pose, step.pose, config_.keyframes))) {
    keyframes_.add(scans_, step.stamp_us, step.pose, keyframe_points(step));
    step.keyframe = true;
    if (first_keyframe && !velocity_known_) startup_features_ = features;
  }
  step.velocity = velocity_;
  pose_ = step.pose;
  last_stamp_us_ = step.stamp_us;
  last_reference_us_ = step.reference_us;
  last_content_hash_ = features.content_hash;
  ++scans_;
}

template <class T>
OdometryStep Odometry::process_scan(const ScanView<T>& scan, std::int64_t stamp_us) {
  if (!extractor_) extractor_.emplace(config_.features);
  check_stamp(stamp_us);
  extractor_->extract(scan, stamp_us, features_);
  return process(features_);
}

OdometryStep Odometry::process(const ScanViewU8& scan, std::int64_t stamp_us) {
  return process_scan(scan, stamp_us);
}

OdometryStep Odometry::process(const ScanViewF32& scan, std::int64_t stamp_us) {
  return process_scan(scan, stamp_us);
}

}  // namespace bfar::odometry
