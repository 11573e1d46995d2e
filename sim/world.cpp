#include "bfar/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bfar/core/error.hpp"

namespace bfar::sim {
namespace {

struct Point {
  double x, y;
};

// Files each point under its cell (CSR: count, prefix, fill).
template <class Grid>
void fill_grid(Grid& grid, const std::vector<Point>& points, double cell) {
  double x_lo = std::numeric_limits<double>::max(), y_lo = x_lo;
  double x_hi = std::numeric_limits<double>::lowest(), y_hi = x_hi;
  for (const Point& p : points) {
    x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
    y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
  }
  grid = Grid{};
  grid.cell = cell;
  if (points.empty()) {
    grid.start.assign(1, 0);
    return;
  }
  grid.x0 = x_lo, grid.y0 = y_lo;
  grid.nx = static_cast<std::size_t>(std::floor((x_hi - x_lo) / cell)) + 1;
  grid.ny = static_cast<std::size_t>(std::floor((y_hi - y_lo) / cell)) + 1;
  const auto cell_of = [&](const Point& p) {
    const auto cx = std::min(grid.nx - 1, static_cast<std::size_t>((p.x - grid.x0) / cell));
    const auto cy = std::min(grid.ny - 1, static_cast<std::size_t>((p.y - grid.y0) / cell));
    return cy * grid.nx + cx;
  };
  grid.start.assign(grid.nx * grid.ny + 1, 0);
  for (const Point& p : points) ++grid.start[cell_of(p) + 1];
  for (std::size_t c = 0; c < grid.nx * grid.ny; ++c) grid.start[c + 1] += grid.start[c];
  grid.items.resize(points.size());
  std::vector<std::uint32_t> fill(grid.start.begin(), grid.start.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    grid.items[fill[cell_of(points[i])]++] = static_cast<std::uint32_t>(i);
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void World::build_index(double cell_m) {
  if (!std::isfinite(cell_m) || cell_m <= 0.0)
    throw ConfigError("world.cell_m", number_text(cell_m), "must be finite and > 0");
  if (segments.size() >= std::numeric_limits<std::uint32_t>::max() ||
      scatterers.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError("world: too many segments or scatterers for the index");
  std::vector<Point> mids;
  mids.reserve(segments.size());
  max_half_length_ = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    if (!finite(s.ax) || !finite(s.ay) || !finite(s.bx) || !finite(s.by))
      throw InputError("world: segment " + std::to_string(i) + " has a non-finite end point");
    mids.push_back({0.5 * (s.ax + s.bx), 0.5 * (s.ay + s.by)});
    max_half_length_ = std::max(max_half_length_, 0.5 * std::hypot(s.bx - s.ax, s.by - s.ay));
  }
  fill_grid(segment_grid_, mids, cell_m);
  std::vector<Point> points;
  points.reserve(scatterers.size());
  for (std::size_t i = 0; i < scatterers.size(); ++i) {
    const Scatterer& p = scatterers[i];
    if (!finite(p.x) || !finite(p.y) || !std::isfinite(p.rcs_db))
      throw InputError("world: scatterer " + std::to_string(i) + " is not finite");
    points.push_back({p.x, p.y});
  }
  fill_grid(scatterer_grid_, points, cell_m);
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    if (vehicles[i].lane >= lanes.size())
      throw InputError("world: vehicle " + std::to_string(i) + " names lane " +
                       std::to_string(vehicles[i].lane) + " of " + std::to_string(lanes.size()));
  indexed_ = true;
}

void World::query_grid(const Grid& grid, double x, double y, double radius,
                       std::vector<std::uint32_t>& out) const {
  if (grid.nx == 0) return;
  const auto clamp_cell = [](double v, std::size_t n) {
    return static_cast<std::size_t>(std::clamp(v, 0.0, static_cast<double>(n - 1)));
  };
  if (x + radius < grid.x0 || y + radius < grid.y0 ||
      x - radius > grid.x0 + static_cast<double>(grid.nx) * grid.cell ||
      y - radius > grid.y0 + static_cast<double>(grid.ny) * grid.cell)
    return;
  const std::size_t cx0 = clamp_cell(std::floor((x - radius - grid.x0) / grid.cell), grid.nx);
  const std::size_t cx1 = clamp_cell(std::floor((x + radius - grid.x0) / grid.cell), grid.nx);
  const std::size_t cy0 = clamp_cell(std::floor((y - radius - grid.y0) / grid.cell), grid.ny);
  const std::size_t cy1 = clamp_cell(std::floor((y + radius - grid.y0) / grid.cell), grid.ny);
  for (std::size_t cy = cy0; cy <= cy1; ++cy)
    for (std::size_t cx = cx0; cx <= cx1; ++cx) {
      const std::size_t c = cy * grid.nx + cx;
      out.insert(out.end(), grid.items.begin() + grid.start[c],
                 grid.items.begin() + grid.start[c + 1]);
    }
}

void World::query(double x, double y, double radius, std::vector<std::uint32_t>& segment_ids,
                  std::vector<std::uint32_t>& scatterer_ids) const {
  if (!indexed_) throw InputError("world: query() before build_index()");
  query_grid(segment_grid_, x, y, radius + max_half_length_, segment_ids);
  query_grid(scatterer_grid_, x, y, radius, scatterer_ids);
}

}  // namespace bfar::sim
