#include "bfar/odometry/nearest_grid.hpp"

#include <algorithm>
#include <cmath>

namespace bfar::odometry {
namespace {

// Row bands are widened by this much before a row is skipped: the cell of a
// point is floor(v * (1 / side)), which rounding can move across a boundary
// by |v| * 2^-52 or so (2e-10 m at kFarM), and the distances are rounded
// too. Beyond kFarM every row is read.
constexpr double kRowMargin = 1e-6;
constexpr double kFarM = 1e6;

// The distance from a coordinate to the row band d rows from its own (whose
// near edges are `below` and `above` away), less the margin.
double gap(std::int64_t d, double below, double above, double side) noexcept {
  const double g = d < 0 ? below + static_cast<double>(-d - 1) * side
                         : above + static_cast<double>(d - 1) * side;
  return std::max(0.0, g - kRowMargin);
}

// The first cell of a box of `max_side` cells within cells [lo, hi] (wider
// than that), centred on `centre` where the range allows.
double box_first(double lo, double hi, double centre, std::int64_t max_side) noexcept {
  const auto side = static_cast<double>(max_side);
  const double first = std::max(lo, centre - std::floor(side / 2.0));
  return std::min(first, hi - side + 1.0);
}

}  // namespace

std::int64_t NearestGrid::cell_of(double v, double first, std::int64_t cells) const noexcept {
  const double g = std::floor(v * inv_side_) - first;
  if (!(g >= 0.0)) return 0;  // NaN too (outside the contract, but never UB)
  if (g > static_cast<double>(cells - 1)) return cells - 1;
  return static_cast<std::int64_t>(g);
}

void NearestGrid::build(std::span<const SurfacePoint> points, double cell_m) {
  side_ = cell_m;
  inv_side_ = 1.0 / cell_m;
  const std::size_t n = points.size();
  packed_.resize(n);
  index_.resize(n);
  cell_.resize(n);
  if (n == 0) {
    width_ = height_ = 0;
    start_.assign(1, 0);
    return;
  }
  double lo_x = 0.0, hi_x = 0.0, lo_y = 0.0, hi_y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double gx = std::floor(points[i].mean.x() * inv_side_);
    const double gy = std::floor(points[i].mean.y() * inv_side_);
    lo_x = i == 0 ? gx : std::min(lo_x, gx);
    hi_x = i == 0 ? gx : std::max(hi_x, gx);
    lo_y = i == 0 ? gy : std::min(lo_y, gy);
    hi_y = i == 0 ? gy : std::max(hi_y, gy);
  }
  // A cloud wider than the box (far outliers) gets the box around its
  // median cell, which outliers cannot drag off the cloud.
  const auto median_cell = [&](bool x) {
    scratch_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      scratch_[i] = std::floor((x ? points[i].mean.x() : points[i].mean.y()) * inv_side_);
    std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2),
                     scratch_.end());
    return scratch_[n / 2];
  };
  const auto max_side = static_cast<double>(kMaxSide);
  first_x_ = hi_x - lo_x + 1.0 <= max_side ? lo_x : box_first(lo_x, hi_x, median_cell(true), kMaxSide);
  first_y_ = hi_y - lo_y + 1.0 <= max_side ? lo_y : box_first(lo_y, hi_y, median_cell(false), kMaxSide);
  width_ = static_cast<std::int64_t>(std::min(hi_x - first_x_ + 1.0, max_side));
  height_ = static_cast<std::int64_t>(std::min(hi_y - first_y_ + 1.0, max_side));

  // Counting sort by cell, stable: input order within a cell.
  start_.assign(static_cast<std::size_t>(width_ * height_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t cx = cell_of(points[i].mean.x(), first_x_, width_);
    const std::int64_t cy = cell_of(points[i].mean.y(), first_y_, height_);
    cell_[i] = static_cast<std::uint32_t>(cy * width_ + cx);
    ++start_[cell_[i] + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  for (std::size_t i = 0; i < n; ++i) {
    // start_[cell] runs ahead as the cell fills, then is moved back below.
    const std::uint32_t at = start_[cell_[i]]++;
    const SurfacePoint& p = points[i];
    packed_[at] = {p.mean.x(), p.mean.y(), p.normal.x(), p.normal.y()};
    index_[at] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t c = start_.size() - 1; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

void NearestGrid::scan(std::uint32_t begin, std::uint32_t end, const Eigen::Vector2d& m,
                       const Eigen::Vector2d& n, double cos_gate, Nearest& best) const noexcept {
  for (std::uint32_t u = begin; u < end; ++u) {
    const Packed& p = packed_[u];
    // The expressions association always used, so the distances are the same bits.
    const double d2 = (Eigen::Vector2d(p.x, p.y) - m).squaredNorm();
    const std::int64_t j = index_[u];
    // Ties go to the lower index: the same argmin in any visiting order.
    if (d2 > best.d2 || (d2 == best.d2 && best.index >= 0 && j > best.index)) continue;
    if (n.dot(Eigen::Vector2d(p.nx, p.ny)) < cos_gate) continue;
    best = {j, d2};
  }
}

NearestGrid::Nearest NearestGrid::find(const Eigen::Vector2d& m, const Eigen::Vector2d& n,
                                       double gate2, double cos_gate,
                                       std::int32_t reach) const noexcept {
  Nearest best{-1, gate2};
  if (packed_.empty()) return best;
  const std::int64_t qx = cell_of(m.x(), first_x_, width_);
  const std::int64_t qy = cell_of(m.y(), first_y_, height_);
  // A row's points lie in its band, or beyond it away from the box for a
  // border row, so its band's distance bounds theirs from below, for a
  // clamped query too.
  const bool prune = std::abs(m.x()) < kFarM && std::abs(m.y()) < kFarM;
  const std::int64_t x_lo = std::max<std::int64_t>(0, qx - reach);
  const std::int64_t x_hi = std::min<std::int64_t>(width_ - 1, qx + reach);
  const double below = m.y() - (first_y_ + static_cast<double>(qy)) * side_;
  const double above = (first_y_ + static_cast<double>(qy + 1)) * side_ - m.y();
  const auto read_row = [&](std::int64_t row) {
    const std::size_t base = static_cast<std::size_t>(row * width_);
    scan(start_[base + static_cast<std::size_t>(x_lo)],
         start_[base + static_cast<std::size_t>(x_hi) + 1], m, n, cos_gate, best);
  };
  read_row(qy);  // the nearest is most often in the query's own row
  for (std::int64_t d = 1; d <= reach; ++d) {
    for (const std::int64_t step : {-d, d}) {
      const std::int64_t row = qy + step;
      if (row < 0 || row >= height_) continue;
      if (prune) {
        const double g = gap(step, below, above, side_);
        if (g * g > best.d2) continue;  // nothing in it can be nearer
      }
      read_row(row);
    }
  }
  return best;
}

}  // namespace bfar::odometry
