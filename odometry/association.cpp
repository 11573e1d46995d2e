#include "bfar/odometry/association.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bfar::odometry {
namespace {

// Cell rectangles are widened by this much before a cell is skipped: the
// cell of a point is floor(x * (1 / side)), which rounding can move across
// a boundary by |x| * 2^-52 or so (2e-10 m at kFarM), and the distances are
// rounded too. Beyond kFarM (and in the clamped cells, spatial_hash.hpp)
// every cell is read, as before.
constexpr double kCellMargin = 1e-6;
constexpr double kFarM = 1e6;

double similarity(double a, double b) noexcept {
  const double hi = std::max(a, b);
  return hi > 0.0 ? std::min(a, b) / hi : 1.0;
}

// w_ij from the moved source normal and the two points' statistics.
double weight_of(ResidualWeighting weighting, const Eigen::Vector2d& source_normal_world,
                 const SurfacePoint& source, const SurfacePoint& target) noexcept {
  const double count = similarity(source.count, target.count);
  const double direction = std::max(0.0, source_normal_world.dot(target.normal));
  const double planarity = similarity(source.planarity, target.planarity);
  switch (weighting) {
    case ResidualWeighting::uniform: return 1.0;
    case ResidualWeighting::count: return count;
    case ResidualWeighting::direction: return direction;
    case ResidualWeighting::planarity: return planarity;
    case ResidualWeighting::combined: return count + direction + planarity;
  }
  return 1.0;
}

// The distance along one axis from a coordinate to the cells `d` steps
// away from its own (whose near edges are `below` and `above` away),
// less the margin; 0 for its own cell.
double gap(std::int32_t d, double below, double above, double side) noexcept {
  double g = 0.0;
  if (d < 0) g = below + static_cast<double>(-d - 1) * side;
  if (d > 0) g = above + static_cast<double>(d - 1) * side;
  return std::max(0.0, g - kCellMargin);
}

// The nearest target of the moved point (m, n) in one keyframe: index and
// squared distance; index -1 when none is within the gate.
struct Nearest {
  std::int64_t j = -1;
  double d2 = 0.0;
};

class NearestSearch {
 public:
  NearestSearch(const Keyframe& keyframe, double gate, double cos_gate) noexcept
      : keyframe_(keyframe),
        index_(keyframe.index),
        gate2_(gate * gate),
        cos_gate_(cos_gate),
        reach_(static_cast<std::int32_t>(std::ceil(gate / keyframe.index.cell_size() - 1e-9))) {}

  Nearest find(const Eigen::Vector2d& m, const Eigen::Vector2d& n) const noexcept {
    const CellCoord centre = index_.coord(m.x(), m.y());
    const double side = index_.cell_size();
    const bool prune = std::abs(m.x()) < kFarM && std::abs(m.y()) < kFarM;
    const double below_x = m.x() - static_cast<double>(centre.ix) * side;
    const double above_x = static_cast<double>(centre.ix + 1) * side - m.x();
    const double below_y = m.y() - static_cast<double>(centre.iy) * side;
    const double above_y = static_cast<double>(centre.iy + 1) * side - m.y();
    Nearest best{-1, gate2_};
    scan(centre.ix, centre.iy, m, n, best);
    for (std::int32_t dy = -reach_; dy <= reach_; ++dy) {
      const double gy = prune ? gap(dy, below_y, above_y, side) : 0.0;
      for (std::int32_t dx = -reach_; dx <= reach_; ++dx) {
        if (dx == 0 && dy == 0) continue;  // read first
        if (prune) {
          const double gx = gap(dx, below_x, above_x, side);
          if (gx * gx + gy * gy > best.d2) continue;  // nothing in it can be nearer
        }
        scan(centre.ix + dx, centre.iy + dy, m, n, best);
      }
    }
    return best;
  }

 private:
  void scan(std::int32_t ix, std::int32_t iy, const Eigen::Vector2d& m, const Eigen::Vector2d& n,
            Nearest& best) const noexcept {
    for (const std::uint32_t j : index_.points_in(ix, iy)) {
      const SurfacePoint& tgt = keyframe_.points[j];
      const double d2 = (tgt.mean - m).squaredNorm();
      // Ties go to the lower index: the same argmin in any visiting order.
      if (d2 > best.d2 || (d2 == best.d2 && best.j >= 0 && j > best.j)) continue;
      if (n.dot(tgt.normal) < cos_gate_) continue;
      best = {j, d2};
    }
  }

  const Keyframe& keyframe_;
  const SpatialHash& index_;
  double gate2_;
  double cos_gate_;
  std::int32_t reach_;
};

}  // namespace

double residual_weight(ResidualWeighting weighting, const SurfacePoint& source_world,
                       const SurfacePoint& target) noexcept {
  return weight_of(weighting, source_world.normal, source_world, target);
}

void associate(std::span<const SurfacePoint> source, const KeyframeWindow& window,
               const io::Pose2& pose, double gate, const RegistrationSettings& settings,
               std::vector<Correspondence>& out) {
  out.clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double cos_gate = std::cos(settings.normal_angle_gate_deg * std::numbers::pi / 180.0);
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Keyframe& keyframe = window[k];
    const NearestSearch search(keyframe, gate, cos_gate);
    for (std::size_t i = 0; i < source.size(); ++i) {
      const SurfacePoint& src = source[i];
      const Eigen::Vector2d m(c * src.mean.x() - s * src.mean.y() + pose.x,
                              s * src.mean.x() + c * src.mean.y() + pose.y);
      const Eigen::Vector2d n(c * src.normal.x() - s * src.normal.y(),
                              s * src.normal.x() + c * src.normal.y());
      const Nearest best = search.find(m, n);
      if (best.j < 0) continue;
      const SurfacePoint& tgt = keyframe.points[static_cast<std::size_t>(best.j)];
      out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(k),
                     static_cast<std::uint32_t>(best.j),
                     weight_of(settings.weighting, n, src, tgt)});
    }
  }
}

}  // namespace bfar::odometry
