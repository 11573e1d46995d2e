#include "bfar/sim/route.hpp"

#include <algorithm>
#include <cmath>

#include "bfar/core/error.hpp"

namespace bfar::sim {

namespace {

/// Position change along a clothoid: x = integral of cos(heading(u)) du, y of
/// sin, heading(u) = yaw + k u + rate u^2 / 2 (no closed form without Fresnel
/// integrals). Composite 4-point Gauss-Legendre, one panel per 0.1 rad of
/// heading change: the integrand is analytic, so the error is far below 1e-9 m.
io::Pose2 advance_clothoid(const io::Pose2& start, double length, double k,
                           double rate) noexcept {
  static constexpr double kNode[4] = {-0.8611363115940526, -0.3399810435848563,
                                      0.3399810435848563, 0.8611363115940526};
  static constexpr double kWeight[4] = {0.3478548451374538, 0.6521451548625461,
                                        0.6521451548625461, 0.3478548451374538};
  const double turning = std::abs(k) * length + 0.5 * std::abs(rate) * length * length;
  const int panels = 1 + static_cast<int>(std::min(turning / 0.1, 1e4));
  const double h = length / panels;
  double x = 0.0, y = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * h;
    for (int q = 0; q < 4; ++q) {
      const double u = mid + 0.5 * h * kNode[q];
      const double heading = start.yaw + k * u + 0.5 * rate * u * u;
      x += kWeight[q] * std::cos(heading);
      y += kWeight[q] * std::sin(heading);
    }
  }
  const double yaw = start.yaw + k * length + 0.5 * rate * length * length;
  return {start.x + 0.5 * h * x, start.y + 0.5 * h * y, io::wrap_angle(yaw)};
}

void check_turn(double angle, double radius) {
  if (!std::isfinite(radius) || radius <= 0.0)
    throw ConfigError("route.radius", number_text(radius), "must be finite and > 0");
  if (!std::isfinite(angle)) throw ConfigError("route.angle", number_text(angle), "must be finite");
}

}  // namespace

io::Pose2 advance(const io::Pose2& start, double length, double curvature,
                  double curvature_rate) noexcept {
  if (curvature_rate != 0.0) return advance_clothoid(start, length, curvature, curvature_rate);
  const double c0 = std::cos(start.yaw), s0 = std::sin(start.yaw);
  const double turn = curvature * length;
  if (std::abs(turn) < 1e-9) {
    // Straight (or a turn too small to matter): the chord is the tangent.
    return {start.x + length * c0, start.y + length * s0, io::wrap_angle(start.yaw + turn)};
  }
  const double yaw = start.yaw + turn;
  return {start.x + (std::sin(yaw) - s0) / curvature, start.y - (std::cos(yaw) - c0) / curvature,
          io::wrap_angle(yaw)};
}

void Route::add_line(double length) { add_arc(length, 0.0); }

void Route::add_arc(double length, double curvature) {
  if (!std::isfinite(length) || length < 0.0)
    throw ConfigError("route.length", number_text(length), "must be finite and >= 0");
  if (!std::isfinite(curvature))
    throw ConfigError("route.curvature", number_text(curvature), "must be finite");
  if (length == 0.0) return;
  const io::Pose2 start = pieces_.empty() ? start_ : end_pose();
  pieces_.push_back({start, length_, length, curvature, 0.0});
  length_ += length;
}

void Route::add_clothoid(double length, double to_curvature) {
  if (!std::isfinite(length) || length < 0.0)
    throw ConfigError("route.length", number_text(length), "must be finite and >= 0");
  if (!std::isfinite(to_curvature))
    throw ConfigError("route.curvature", number_text(to_curvature), "must be finite");
  if (length == 0.0) return;
  const double k0 = end_curvature();
  const io::Pose2 start = pieces_.empty() ? start_ : end_pose();
  pieces_.push_back({start, length_, length, k0, (to_curvature - k0) / length});
  length_ += length;
}

void Route::add_smooth_turn(double angle, double radius, double transition) {
  check_turn(angle, radius);
  if (!std::isfinite(transition) || transition < 0.0)
    throw ConfigError("route.transition", number_text(transition), "must be finite and >= 0");
  // Each clothoid turns by k L / 2, the arc by k (|angle| R - L): |angle| in all.
  const double k = (angle >= 0.0 ? 1.0 : -1.0) / radius;
  const double ramp = std::min(transition, std::abs(angle) * radius);
  add_clothoid(ramp, k);
  add_arc(std::abs(angle) * radius - ramp, k);
  add_clothoid(ramp, 0.0);
}

io::Pose2 smooth_turn_end(double angle, double radius, double transition) {
  Route turn(io::Pose2{0.0, 0.0, 0.0});
  turn.add_smooth_turn(angle, radius, transition);
  return turn.end_pose();
}

void Route::add_turn(double angle, double radius) {
  check_turn(angle, radius);
  add_arc(std::abs(angle) * radius, (angle >= 0.0 ? 1.0 : -1.0) / radius);
}

io::Pose2 Route::end_pose() const noexcept {
  if (pieces_.empty()) return start_;
  const RoutePiece& last = pieces_.back();
  return advance(last.start, last.length, last.curvature, last.curvature_rate);
}

double Route::end_curvature() const noexcept {
  if (pieces_.empty()) return 0.0;
  const RoutePiece& last = pieces_.back();
  return last.curvature + last.curvature_rate * last.length;
}

const RoutePiece* Route::piece_at(double s) const noexcept {
  if (pieces_.empty() || s < 0.0 || s > length_) return nullptr;
  // The last piece whose start is <= s.
  const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                   [](double v, const RoutePiece& p) { return v < p.s0; });
  return &*(it == pieces_.begin() ? it : std::prev(it));
}

io::Pose2 Route::pose_at(double s) const noexcept {
  if (s <= 0.0 || pieces_.empty()) return advance(start_, s, 0.0);
  if (s >= length_) return advance(end_pose(), s - length_, 0.0);
  const RoutePiece* p = piece_at(s);
  return advance(p->start, s - p->s0, p->curvature, p->curvature_rate);
}

io::Pose2 Route::offset_pose_at(double s, double lateral) const noexcept {
  io::Pose2 p = pose_at(s);
  p.x -= lateral * std::sin(p.yaw);
  p.y += lateral * std::cos(p.yaw);
  return p;
}

double Route::curvature_at(double s) const noexcept {
  const RoutePiece* p = piece_at(s);
  return p == nullptr ? 0.0 : p->curvature + p->curvature_rate * (s - p->s0);
}

}  // namespace bfar::sim
