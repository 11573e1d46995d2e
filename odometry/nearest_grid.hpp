// NearestGrid: a keyframe's surface points (world frame) in the square cells
// of a dense row-major grid over their bounding box, for association's
// search (association.hpp): the nearest point to a query within a gate whose
// normal passes the normal gate, ties to the lower point index.
//
// Why not the SpatialHash it replaced: association asks this up to 25
// neighbouring cells per source point, keyframe and round, and a hash lookup
// per cell, through 112-byte SurfacePoints, was half of a registration's
// time. Here the points are sorted by cell, row by row, with only the mean
// and the normal packed (32 bytes a point), so the 2r + 1 cells of one grid
// row around a query are one contiguous run of points: a search reads 2r + 1
// runs (r = ceil(gate / side)), skipping rows farther than the best so far.
//
// Cells are floor(x / side), floor(y / side), as the SpatialHash's, offset
// by the box's first cell. The box is at most kMaxSide cells a side, around
// the median cell of a cloud wider than that; a point outside it (a far
// outlier) is put in the border cell it is clamped to,
// and queries are clamped alike. Clamping moves two cells no further apart,
// so every point within reach of a query stays within reach of the clamped
// query and the result is exact; such outliers are only slower to search.
//
// Contract: coordinates must be finite; gate2 >= 0, reach >= 0. No errors.
// Allocation: build() reuses its buffers, none once they have held as many
// points and cells. find() is const, allocates nothing, and may run
// concurrently with other finds.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bfar/odometry/surface_points.hpp"

namespace bfar::odometry {

class NearestGrid {
 public:
  /// Cells a side at most (points beyond are clamped into the border).
  static constexpr std::int64_t kMaxSide = 1024;

  /// The nearest point: its index in build()'s span and squared distance;
  /// index -1 when none is within the gate.
  struct Nearest {
    std::int64_t index = -1;
    double d2 = 0.0;
  };

  /// Sorts the means and normals of `points` into cells of side `cell_m` (> 0).
  void build(std::span<const SurfacePoint> points, double cell_m);

  double cell_size() const noexcept { return side_; }
  std::size_t size() const noexcept { return index_.size(); }

  /// The point j nearest to `m` with |q_j - m|^2 <= gate2 and
  /// n . n_j >= cos_gate, among the cells at most `reach` cells from m's.
  Nearest find(const Eigen::Vector2d& m, const Eigen::Vector2d& n, double gate2, double cos_gate,
               std::int32_t reach) const noexcept;

 private:
  struct Packed {
    double x, y, nx, ny;
  };

  // The grid column (row) of coordinate v: the global cell floor(v / side)
  // less the box's first, clamped into [0, cells - 1].
  std::int64_t cell_of(double v, double first, std::int64_t cells) const noexcept;
  // Scans points [begin, end) for a better candidate than `best`.
  void scan(std::uint32_t begin, std::uint32_t end, const Eigen::Vector2d& m,
            const Eigen::Vector2d& n, double cos_gate, Nearest& best) const noexcept;

  double side_ = 1.0;
  double inv_side_ = 1.0;
  double first_x_ = 0.0;  // the box's first global cell, x and y
  double first_y_ = 0.0;
  std::int64_t width_ = 0;  // cells
  std::int64_t height_ = 0;
  std::vector<std::uint32_t> start_;      // per cell + 1, row-major: first of its points
  std::vector<Packed> packed_;            // points sorted by cell (input order within one)
  std::vector<std::uint32_t> index_;      // per sorted point: its index in build()'s span
  std::vector<std::uint32_t> cell_;       // per input point: its cell (build scratch)
  std::vector<double> scratch_;           // build scratch: cells, for the median
};

}  // namespace bfar::odometry
