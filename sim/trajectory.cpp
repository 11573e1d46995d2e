#include "bfar/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::sim {
namespace {

void require_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0)
    throw ConfigError(field, number_text(value), "must be finite and > 0");
}

}  // namespace

Trajectory::Trajectory(Route route, double cruise_mps, std::vector<Stop> stops,
                       const MotionLimits& limits)
    : route_(std::move(route)), stops_(std::move(stops)), cruise_(cruise_mps) {
  require_positive("speed_mps", cruise_mps);
  require_positive("limits.accel_mps2", limits.accel_mps2);
  require_positive("limits.decel_mps2", limits.decel_mps2);
  require_positive("limits.lateral_mps2", limits.lateral_mps2);
  const double length = route_.length();
  require_positive("route.length", length);

  const auto n = static_cast<std::size_t>(std::ceil(length / ds_)) + 1;
  std::vector<double> s(n), vmax(n), dwell(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = std::min(static_cast<double>(i) * ds_, length);
    const double k = std::abs(route_.curvature_at(s[i]));
    vmax[i] = k > 0.0 ? std::min(cruise_mps, std::sqrt(limits.lateral_mps2 / k)) : cruise_mps;
  }
  for (const Stop& stop : stops_) {
    if (!std::isfinite(stop.s) || stop.s <= 0.0 || stop.s >= length)
      throw ConfigError("stop.s", number_text(stop.s),
                        "must lie inside the route (0, " + number_text(length) + ")");
    if (!std::isfinite(stop.dwell_s) || stop.dwell_s < 0.0)
      throw ConfigError("stop.dwell_s", number_text(stop.dwell_s), "must be finite and >= 0");
    // Index >= 1 and < n-1: the vehicle always arrives at and leaves a stop.
    const auto i =
        std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(stop.s / ds_)), 1, n - 2);
    vmax[i] = 0.0;
    dwell[i] += stop.dwell_s;
  }

  // Feasible speeds: forward (acceleration) then backward (braking) passes.
  std::vector<double> v = vmax;
  for (std::size_t i = 0; i + 1 < n; ++i)
    v[i + 1] =
        std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * limits.accel_mps2 * (s[i + 1] - s[i])));
  for (std::size_t i = n - 1; i > 0; --i)
    v[i - 1] =
        std::min(v[i - 1], std::sqrt(v[i] * v[i] + 2.0 * limits.decel_mps2 * (s[i] - s[i - 1])));

  t_arrive_.assign(n, 0.0);
  samples_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double step = s[i + 1] - s[i];
    const double depart = t_arrive_[i] + dwell[i];
    // Constant acceleration between samples: dt = 2 ds / (v0 + v1). Two
    // consecutive zero speeds cannot occur (stops are isolated samples and
    // the forward pass leaves each of them at sqrt(2 a ds) > 0).
    const double dt = step > 0.0 ? 2.0 * step / std::max(v[i] + v[i + 1], 1e-9) : 0.0;
    samples_[i] = {s[i], v[i], depart, depart + dt, dt > 0.0 ? (v[i + 1] - v[i]) / dt : 0.0};
    t_arrive_[i + 1] = depart + dt;
  }
}

const Trajectory::Sample* Trajectory::sample_at(double t) const noexcept {
  // The last interval that the vehicle has left its start sample of by t.
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double v, const Sample& x) { return v < x.t0; });
  return it == samples_.begin() ? nullptr : &*std::prev(it);
}

double Trajectory::distance_at(double t) const noexcept {
  if (samples_.empty()) return 0.0;
  if (t <= 0.0) return samples_.front().v * t;
  const Sample* x = sample_at(t);
  if (x == nullptr) return 0.0;  // standing at a stop at s = 0 (not produced: stops are inside)
  if (t >= x->t1) {
    // Past this interval: either dwelling at the next sample or past the end.
    const std::size_t i = static_cast<std::size_t>(x - samples_.data());
    if (i + 1 < samples_.size()) return samples_[i + 1].s;  // dwelling at a stop
    const double v_end = x->v + x->a * (x->t1 - x->t0);
    return route_.length() + v_end * (t - x->t1);
  }
  const double tau = t - x->t0;
  return x->s + x->v * tau + 0.5 * x->a * tau * tau;
}

double Trajectory::speed_at(double t) const noexcept {
  if (samples_.empty()) return 0.0;
  if (t <= 0.0) return samples_.front().v;
  const Sample* x = sample_at(t);
  if (x == nullptr) return 0.0;
  const std::size_t i = static_cast<std::size_t>(x - samples_.data());
  if (t >= x->t1 && i + 1 < samples_.size()) return 0.0;  // dwelling at a stop
  return x->v + x->a * (std::min(t, x->t1) - x->t0);
}

io::Pose2 Trajectory::pose_at(double t) const noexcept { return route_.pose_at(distance_at(t)); }

}  // namespace bfar::sim
