#include "bfar/sim/simulator.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "bfar/core/error.hpp"
#include "bfar/core/fnv1a.hpp"
#include "bfar/sim/random.hpp"

namespace bfar::sim {
namespace {

constexpr double kMaxLengthM = 200000.0;
constexpr double kMaxSpeedMps = 70.0;

void validate(const SimulatorConfig& c, bool own_scene) {
  if (c.length_m) {
    const double l = *c.length_m;
    if (!std::isfinite(l) || l <= 0.0 || l > kMaxLengthM)
      throw ConfigError("length_m", number_text(l), "must be in (0, 200000] metres");
  } else if (c.frames < 1 || c.frames > kMaxFrames) {
    throw ConfigError("frames", std::to_string(c.frames),
                      "must be in [1, " + std::to_string(kMaxFrames) + "]");
  }
  if (own_scene && c.speed_mps) {
    const double v = *c.speed_mps;
    if (!std::isfinite(v) || v <= 0.0 || v > kMaxSpeedMps)
      throw ConfigError("speed_mps", number_text(v), "must be in (0, 70] m/s");
  }
}

}  // namespace

Simulator::Simulator(const SimulatorConfig& config) : config_(config) {
  validate(config_, true);
  radar_ =
      std::make_shared<const RadarModel>(config_.radar, stream_seed(config_.seed, Stream::sensor));
  const double speed = config_.speed_mps.value_or(default_speed_mps(config_.scenario));
  const double period = radar_->config().period_s();
  // The route must hold the distance driven (at most the cruise speed times
  // the sweeps' time, or length_m); traffic must cover the sequence's time
  // (stops included for a given length: generously over-estimated).
  const double drive =
      config_.length_m ? *config_.length_m : static_cast<double>(config_.frames) * period * speed;
  const double duration = config_.length_m ? 1.5 * drive / speed + 0.03 * drive + 30.0
                                           : static_cast<double>(config_.frames) * period;
  Scene scene = build_scene({config_.scenario, config_.seed, drive + 50.0, duration, speed});
  world_ = std::move(scene.world);
  trajectory_ = std::move(scene.trajectory);
  finish_setup();
}

Simulator::Simulator(const SimulatorConfig& config, World world, Trajectory trajectory)
    : config_(config), world_(std::move(world)), trajectory_(std::move(trajectory)) {
  validate(config_, false);
  radar_ =
      std::make_shared<const RadarModel>(config_.radar, stream_seed(config_.seed, Stream::sensor));
  world_.build_index();
  finish_setup();
}

void Simulator::finish_setup() {
  const double period = radar_->config().period_s();
  if (config_.length_m) {
    const double length = *config_.length_m;
    const double cruise = trajectory_.cruise_mps();
    auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(length / (cruise * period) - 1e-9)));
    // Stops and slow turns need more sweeps than the cruise-speed estimate.
    while (trajectory_.distance_at(static_cast<double>(n) * period) < length - 1e-9) {
      if (++n > kMaxFrames)
        throw ConfigError("length_m", number_text(length),
                          "needs more than " + std::to_string(kMaxFrames) + " frames");
    }
    frames_ = n;
  } else {
    frames_ = config_.frames;
  }
  first_stamp_us_ = config_.first_stamp_us.value_or(
      kDefaultEpochUs + static_cast<std::int64_t>(mix64(config_.seed) % 86400ULL) * 1000000);
}

std::int64_t Simulator::first_azimuth_stamp_us(std::size_t i) const noexcept {
  return first_stamp_us_ + std::llround(static_cast<double>(i) * radar_->config().period_s() * 1e6);
}

std::int64_t Simulator::reference_stamp_us(std::size_t i) const noexcept {
  // The renderer stamps azimuth j at first + round(j P / n): the middle of
  // the first and the last of those, rounded down as features.hpp does.
  const RadarConfig& c = radar_->config();
  const double step_us = c.period_s() * 1e6 / static_cast<double>(c.azimuths);
  const std::int64_t last = std::llround(static_cast<double>(c.azimuths - 1) * step_us);
  return first_azimuth_stamp_us(i) + last / 2;
}

double Simulator::time_of(std::int64_t stamp_us) const noexcept {
  return static_cast<double>(stamp_us - first_stamp_us_) * 1e-6;
}

io::Pose2 Simulator::pose_at_stamp(std::int64_t stamp_us) const noexcept {
  return trajectory_.pose_at(time_of(stamp_us));
}

io::Pose2 Simulator::relative_pose(std::size_t i) const noexcept {
  if (i == 0) return io::Pose2::identity();
  return io::between(pose(i - 1), pose(i));
}

double Simulator::duration_s() const noexcept {
  return static_cast<double>(frames_) * radar_->config().period_s();
}

double Simulator::path_length_m() const noexcept { return trajectory_.distance_at(duration_s()); }

// FNV-1a over the stamps and poses (their bytes), the first scan and the last.
std::string Simulator::output_key() const {
  Fnv1a h;
  for (std::size_t i = 0; i < frames_; ++i) {
    const std::int64_t stamp = stamp_us(i);
    const io::Pose2 p = pose(i);
    h.add(&stamp, sizeof stamp);
    h.add(&p.x, sizeof p.x);
    h.add(&p.y, sizeof p.y);
    h.add(&p.yaw, sizeof p.yaw);
  }
  ScanRenderer renderer = make_renderer();
  ScanU8 scan;
  for (const std::size_t i : {std::size_t{0}, frames_ - 1}) {
    render(i, renderer, scan);
    h.add(scan.data.data(), scan.data.size());
  }
  return h.hex();
}

void Simulator::render(std::size_t i, ScanRenderer& renderer, ScanU8& out) const {
  if (i >= frames_)
    throw InputError("simulator: frame " + std::to_string(i) + " of " + std::to_string(frames_));
  if (&renderer.radar() != radar_.get())
    throw InputError("simulator: the renderer was not made by this simulator (make_renderer)");
  ScanRequest request;
  request.t0_s = static_cast<double>(i) * radar_->config().period_s();
  request.stamp0_us = first_azimuth_stamp_us(i);
  request.noise_seed = stream_seed(config_.seed, Stream::scan, i);
  renderer.render(world_, trajectory_, request, out);
}

SimFrame Simulator::frame(std::size_t i) const {
  ScanRenderer renderer = make_renderer();
  SimFrame f;
  render(i, renderer, f.scan);
  f.pose = pose(i);
  f.stamp_us = stamp_us(i);
  return f;
}

}  // namespace bfar::sim
