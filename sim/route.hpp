// A planar route: a chain of straight lines, circular arcs and clothoids
// (Euler spirals: curvature linear in arc length) parameterized by arc length
// s, with continuous position and heading.
//
// Why clothoids: a vehicle cannot turn its steering wheel instantly, so its
// curvature (and yaw rate) is continuous. Roads are built that way too
// (transition curves). A line followed directly by an arc steps the yaw rate
// within one sweep (0 to 34 deg/s on a 7 m urban corner), which no real
// trajectory does and which a constant-velocity motion model is not meant to
// absorb; add_smooth_turn ramps the curvature in and out instead.
//
// Frames: the route lives in the simulated world frame (z up, yaw
// counter-clockwise from +x). pose_at(s) is T_{world<-vehicle} of a vehicle
// on the route at s, x forward and y to its left (io/pose2.hpp). Outside
// [0, length()] the route continues straight along its end tangents, so
// traffic that drives past an end stays well defined.
//
// Errors: add_line / add_arc throw ConfigError for a non-finite or negative
// length or a non-finite curvature. Queries are const, thread-safe and do
// not allocate.
#pragma once

#include <vector>

#include "bfar/io/pose2.hpp"

namespace bfar::sim {

struct RoutePiece {
  io::Pose2 start;         ///< pose at the start of the piece
  double s0 = 0.0;         ///< arc length at the start of the piece
  double length = 0.0;     ///< metres
  double curvature = 0.0;  ///< 1/m at the start, > 0 turns left; 0 is a straight line
  double curvature_rate = 0.0;  ///< d curvature / ds (1/m^2): a clothoid when != 0
};

class Route {
 public:
  Route() = default;
  explicit Route(const io::Pose2& start) : start_(start) {}

  /// Appends a straight piece of `length` metres.
  void add_line(double length);
  /// Appends an arc of `length` metres and signed `curvature` (1/m, > 0 left).
  void add_arc(double length, double curvature);
  /// Appends an arc turning by `angle` radians (> 0 left) on radius `radius` > 0.
  void add_turn(double angle, double radius);
  /// Appends a clothoid of `length` metres whose curvature goes linearly from
  /// the route's current end curvature to `to_curvature`.
  void add_clothoid(double length, double to_curvature);
  /// Appends a turn by `angle` radians on radius `radius` whose curvature
  /// ramps up and back down along clothoids of `transition` metres each (the
  /// arc between them is shortened so the heading still changes by `angle`;
  /// a turn shorter than 2 transitions becomes two clothoids of |angle|
  /// radius metres, peaking at 1/radius). Starts from the route's current end
  /// curvature, which should be 0 (after a line). transition >= 0; 0 is
  /// add_turn.
  void add_smooth_turn(double angle, double radius, double transition);

  double length() const noexcept { return length_; }
  const std::vector<RoutePiece>& pieces() const noexcept { return pieces_; }
  io::Pose2 start_pose() const noexcept { return start_; }
  io::Pose2 end_pose() const noexcept;

  /// The pose at arc length s (extrapolated straight outside [0, length()]).
  io::Pose2 pose_at(double s) const noexcept;
  /// The pose at arc length s moved `lateral` metres to the left of the route.
  io::Pose2 offset_pose_at(double s, double lateral) const noexcept;
  /// Curvature at s (0 outside the route).
  double curvature_at(double s) const noexcept;
  /// Curvature at the end of the route (0 when empty).
  double end_curvature() const noexcept;

 private:
  const RoutePiece* piece_at(double s) const noexcept;

  io::Pose2 start_{};
  std::vector<RoutePiece> pieces_;
  double length_ = 0.0;
};

/// Clothoid length per metre of turn radius that the scenes use: a 7 m urban
/// corner ramps in over 5.25 m (about 1.3 s at turning speed), a 1 km highway
/// bend over hundreds of metres.
inline constexpr double kTransitionPerRadius = 0.75;

/// The pose reached from `start` after `length` metres with curvature
/// `curvature` at the start, changing by `curvature_rate` per metre (a
/// circular arc when 0: closed form; else Gauss-Legendre quadrature of the
/// heading, error below 1e-9 m for the turns a route holds).
io::Pose2 advance(const io::Pose2& start, double length, double curvature,
                  double curvature_rate = 0.0) noexcept;

/// Where add_smooth_turn(angle, radius, transition) ends, seen from its start
/// (a pose in the frame of the turn's first point): what a scene needs to
/// place the turn so it ends on a given lane.
io::Pose2 smooth_turn_end(double angle, double radius, double transition);

}  // namespace bfar::sim
