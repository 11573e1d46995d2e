// A small, honest synthetic spinning radar for the odometry tests (the real
// simulator lives in sim/; these tests must not depend on it).
//
// World: line segments (walls, façades, parked cars) and discs (poles,
// trees, vegetation), each with a peak return level and an opacity (1 =
// solid; < 1 lets part of the beam through, like vegetation). Vehicle:
// piecewise-constant body twist, integrated in closed form (independently
// of the library's se2). Sensor: `azimuths` rows per turn of `period_s`,
// azimuth a measured at t0 + a * period / azimuths along angle
// 2 pi a / azimuths, from the pose at that instant (motion skew). Each bin
// gets exponential speckle over a floor (optionally stronger at near
// range); every surface a ray meets (in range order, until the beam is used
// up) adds a return spread over a few bins around its range (range
// sidelobes), with multiplicative speckle; `beam_rays` rays across the beam
// width smear targets over neighbouring azimuths. Values are log-like
// counts, clipped to uint8.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "bfar/io/pose2.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::odometry::test {

struct Wall {
  double ax, ay, bx, by;
  double level = 100.0;  // peak count of its return
  double opacity = 1.0;
};

struct Disc {
  double cx, cy, radius;
  double level = 95.0;
  double opacity = 1.0;
};

struct World {
  std::vector<Wall> walls;
  std::vector<Disc> discs;
};

/// Adds the four walls of an axis-aligned rectangle.
inline void add_box(World& w, double x0, double y0, double x1, double y1, double level) {
  w.walls.push_back({x0, y0, x1, y0, level, 1.0});
  w.walls.push_back({x1, y0, x1, y1, level, 1.0});
  w.walls.push_back({x1, y1, x0, y1, level, 1.0});
  w.walls.push_back({x0, y1, x0, y0, level, 1.0});
}

/// A town street about `length` metres long along +x, centred on y = 0:
/// blocks of rectangular buildings on both sides separated by alleys and
/// cross streets (so corners and side walls constrain the motion along the
/// street), parked cars, poles and trees at the kerbs, and semi-transparent
/// vegetation behind the buildings.
inline World make_street(double length, std::uint32_t seed, double half_width = 12.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  World w;
  for (int side = -1; side <= 1; side += 2) {
    double x = -60.0;
    while (x < length + 60.0) {
      const double building = 12.0 + 22.0 * u(rng);
      const double near = half_width + 3.0 * u(rng), far = near + 8.0 + 14.0 * u(rng);
      add_box(w, x, side * near, x + building, side * far, 90.0 + 20.0 * u(rng));
      x += building + (u(rng) < 0.3 ? 10.0 + 6.0 * u(rng) : 3.0 + 4.0 * u(rng));
    }
    for (double px = -50.0; px < length + 50.0; px += 12.0 + 10.0 * u(rng)) {
      w.discs.push_back({px, side * (half_width - 1.5), 0.15, 85.0 + 15.0 * u(rng), 1.0});
    }
    for (double px = -40.0; px < length + 40.0; px += 20.0 + 30.0 * u(rng)) {
      w.discs.push_back({px, side * (half_width - 1.0), 0.4 + 0.4 * u(rng), 80.0, 0.6});
    }
    for (double cx = -40.0; cx < length + 40.0; cx += 15.0 + 40.0 * u(rng)) {
      const double y0 = side * (half_width - 4.5), y1 = y0 + side * 1.8;
      add_box(w, cx, std::min(y0, y1), cx + 4.2, std::max(y0, y1), 95.0);
    }
  }
  for (int i = 0; i < 40; ++i) {
    const double side = u(rng) < 0.5 ? -1.0 : 1.0;
    w.discs.push_back({-50.0 + (length + 100.0) * u(rng),
                       side * (half_width + 25.0 + 25.0 * u(rng)), 1.0 + 2.0 * u(rng),
                       75.0 + 10.0 * u(rng), 0.35});
  }
  return w;
}

/// Piecewise-constant twist: segment k lasts duration[k] with (v, omega).
struct Trajectory {
  struct Piece {
    double duration, v, omega;
  };
  std::vector<Piece> pieces;

  /// T_{world<-body}(t), world = the body frame at t = 0.
  io::Pose2 pose(double t) const {
    double x = 0.0, y = 0.0, yaw = 0.0;
    for (const Piece& p : pieces) {
      const double dt = std::min(t, p.duration);
      if (dt <= 0.0) break;
      // Closed-form arc (straight line when omega = 0).
      if (std::abs(p.omega) < 1e-12) {
        x += p.v * dt * std::cos(yaw);
        y += p.v * dt * std::sin(yaw);
      } else {
        const double r = p.v / p.omega;
        x += r * (std::sin(yaw + p.omega * dt) - std::sin(yaw));
        y += r * (-std::cos(yaw + p.omega * dt) + std::cos(yaw));
      }
      yaw += p.omega * dt;
      t -= dt;
    }
    if (t > 0.0 && !pieces.empty()) {  // hold the last twist beyond the end
      const Piece& p = pieces.back();
      Trajectory tail{{{t, p.v, p.omega}}};
      return io::Pose2{x, y, yaw} * tail.pose(t);
    }
    return {x, y, io::wrap_angle(yaw)};
  }
};

struct RadarModel {
  std::size_t azimuths = 400;
  std::size_t bins = 1500;
  double resolution_m = 0.0438;
  double period_s = 0.25;    // 4 Hz
  double noise_mean = 8.0;   // exponential speckle mean, counts (far range)
  double near_noise = 0.0;   // extra speckle mean at range 0, decaying over near_noise_m
  double near_noise_m = 30.0;
  double floor = 2.0;        // added to every bin
  double spread_bins = 2.0;  // half-width of a return in bins
  double min_range_m = 0.0;  // nothing rendered nearer (vehicle)
  // Beam: `beam_rays` rays spread over `beam_width_deg` per azimuth, the
  // outer ones attenuated (about -3 dB, 6 counts, at the beam edge), so
  // targets smear over neighbouring azimuths as with a real 1.8 deg beam.
  int beam_rays = 1;
  double beam_width_deg = 1.8;
};

/// Range along the ray (ox, oy) + s (dx, dy), s > 0, to a wall, or -1.
inline double hit_wall(const Wall& w, double ox, double oy, double dx, double dy) {
  const double ex = w.bx - w.ax, ey = w.by - w.ay;
  const double den = dx * ey - dy * ex;
  if (std::abs(den) < 1e-12) return -1.0;
  const double qx = w.ax - ox, qy = w.ay - oy;
  const double s = (qx * ey - qy * ex) / den;
  const double u = (qx * dy - qy * dx) / den;
  return (s > 0.0 && u >= 0.0 && u <= 1.0) ? s : -1.0;
}

inline double hit_disc(const Disc& d, double ox, double oy, double dx, double dy) {
  const double qx = d.cx - ox, qy = d.cy - oy;
  const double along = qx * dx + qy * dy;
  if (along <= 0.0) return -1.0;
  const double perp2 = qx * qx + qy * qy - along * along;
  const double r2 = d.radius * d.radius;
  if (perp2 > r2) return -1.0;
  return along - std::sqrt(r2 - perp2);
}

/// Renders one turn starting at t0_s (seconds on the trajectory's clock).
/// Timestamps are microseconds: round(1e6 * time).
inline ScanU8 render(const World& world, const Trajectory& trajectory, double t0_s,
                     const RadarModel& m, std::mt19937& rng) {
  ScanU8 scan = ScanU8::zeros(m.azimuths, m.bins, m.resolution_m);
  std::exponential_distribution<double> speckle(1.0);
  struct Hit {
    double range, level, opacity;
  };
  std::vector<Hit> hits;
  std::vector<double> row(m.bins);
  for (std::size_t a = 0; a < m.azimuths; ++a) {
    const double t = t0_s + m.period_s * static_cast<double>(a) / static_cast<double>(m.azimuths);
    scan.timestamps_us[a] = static_cast<std::int64_t>(std::llround(t * 1e6));
    const double angle = 2.0 * std::numbers::pi * static_cast<double>(a) /
                         static_cast<double>(m.azimuths);
    scan.angles_rad[a] = angle;
    const io::Pose2 sensor = trajectory.pose(t);
    for (std::size_t b = 0; b < m.bins; ++b) {
      const double range = (static_cast<double>(b) + 0.5) * m.resolution_m;
      const double mean = m.noise_mean + m.near_noise * std::exp(-range / m.near_noise_m);
      row[b] = m.floor + mean * speckle(rng);
    }
    for (int ray = 0; ray < m.beam_rays; ++ray) {
      // Offset across the beam in [-1/2, 1/2] of its width, and its loss.
      const double across = m.beam_rays == 1 ? 0.0 : static_cast<double>(ray) / (m.beam_rays - 1) - 0.5;
      const double beam_loss = 24.0 * across * across;  // 6 counts at the edges
      const double ray_angle = angle + across * m.beam_width_deg * std::numbers::pi / 180.0;
      const double dx = std::cos(sensor.yaw + ray_angle), dy = std::sin(sensor.yaw + ray_angle);
      hits.clear();
      for (const Wall& w : world.walls) {
        const double s = hit_wall(w, sensor.x, sensor.y, dx, dy);
        if (s > 0.0) hits.push_back({s, w.level, w.opacity});
      }
      for (const Disc& d : world.discs) {
        const double s = hit_disc(d, sensor.x, sensor.y, dx, dy);
        if (s > 0.0) hits.push_back({s, d.level, d.opacity});
      }
      std::sort(hits.begin(), hits.end(),
                [](const Hit& x, const Hit& y) { return x.range < y.range; });
      double beam = 1.0;
      for (const Hit& h : hits) {
        if (beam < 0.1 || h.range < m.min_range_m) break;
        const double centre = h.range / m.resolution_m - 0.5;  // bin whose centre is at h.range
        const auto lo = static_cast<std::ptrdiff_t>(std::floor(centre - m.spread_bins));
        const auto hi = static_cast<std::ptrdiff_t>(std::ceil(centre + m.spread_bins));
        // Returns fade slowly with range (log-compressed counts).
        const double level = h.level * beam - 6.0 * std::log10(1.0 + h.range / 10.0) - beam_loss;
        for (std::ptrdiff_t b = lo; b <= hi; ++b) {
          if (b < 0 || b >= static_cast<std::ptrdiff_t>(m.bins)) continue;
          const double off = (static_cast<double>(b) - centre) / m.spread_bins;
          const double shape = std::exp(-2.0 * off * off);
          const double value = level * shape * (0.85 + 0.3 * std::min(1.0, speckle(rng) / 3.0));
          row[static_cast<std::size_t>(b)] = std::max(row[static_cast<std::size_t>(b)], value);
        }
        beam *= 1.0 - h.opacity;
      }
    }
    for (std::size_t b = 0; b < m.bins; ++b) {
      scan.at(a, b) = static_cast<std::uint8_t>(std::clamp(std::lround(row[b]), 0L, 255L));
    }
  }
  return scan;
}

}  // namespace bfar::odometry::test
