// SpatialHash: points grouped into square cells of a fixed side, for
// fixed-radius neighbour search in O(points in the nearby cells).
//
// Cells are numbered in the order their first point appears, and each cell
// lists its points in input order, so iteration order depends only on the
// input (deterministic). The cell table is an open-addressing hash of the
// integer cell coordinates (floor(x / side), floor(y / side)), sized by the
// cells (spatial_hash.cpp); memory is O(points), independent of the extent
// of the cloud.
//
// Contract: coordinates must be finite; cell coordinates are clamped to
// +-2^30 (far beyond any radar range at the 0.05 m minimum side). No
// errors. Allocation: build() reuses its buffers; none once they have seen
// as many points and cells. Queries never allocate. Threads: const queries may run
// concurrently; build() needs exclusive access.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace bfar::odometry {

struct CellCoord {
  std::int32_t ix = 0;
  std::int32_t iy = 0;
};

class SpatialHash {
 public:
  /// Groups `n` points, where xy(i, x, y) writes point i's coordinates, into
  /// cells of side `cell_m` (> 0).
  template <class XY>
  void build(std::size_t n, double cell_m, XY&& xy) {
    cell_m_ = cell_m;
    inv_cell_ = 1.0 / cell_m;
    coords_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0, y = 0.0;
      xy(i, x, y);
      coords_[i] = coord(x, y);
    }
    index_coords();
  }

  double cell_size() const noexcept { return cell_m_; }
  std::size_t cells() const noexcept { return cell_coords_.size(); }
  std::size_t size() const noexcept { return indices_.size(); }

  CellCoord coord(double x, double y) const noexcept {
    return {clamp_cell(std::floor(x * inv_cell_)), clamp_cell(std::floor(y * inv_cell_))};
  }

  /// Indices of the points in cell (ix, iy); empty when it has none.
  std::span<const std::uint32_t> points_in(std::int32_t ix, std::int32_t iy) const noexcept;
  /// The number k of cell (ix, iy), or -1 when it has no points.
  std::int32_t cell_number(std::int32_t ix, std::int32_t iy) const noexcept;
  /// All point indices, grouped by cell in cell order: cell k's are
  /// [cell_begin(k), cell_begin(k + 1)), the order of cell_points(k).
  std::span<const std::uint32_t> indices() const noexcept { return indices_; }
  std::size_t cell_begin(std::size_t k) const noexcept { return start_[k]; }
  /// Indices of the points of cell number k (0 <= k < cells()).
  std::span<const std::uint32_t> cell_points(std::size_t k) const noexcept {
    return {indices_.data() + start_[k], indices_.data() + start_[k + 1]};
  }
  CellCoord cell_coord(std::size_t k) const noexcept { return cell_coords_[k]; }

 private:
  static std::int32_t clamp_cell(double v) noexcept {
    constexpr double kLimit = 1073741824.0;  // 2^30
    return static_cast<std::int32_t>(v < -kLimit ? -kLimit : (v > kLimit ? kLimit : v));
  }
  static std::uint64_t key_of(CellCoord c) noexcept {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.ix)) << 32) |
           static_cast<std::uint32_t>(c.iy);
  }
  static constexpr std::size_t kMinSlots = 64;
  std::size_t slot_of(std::uint64_t key) const noexcept;
  void grow();
  void index_coords();

  double cell_m_ = 1.0;
  double inv_cell_ = 1.0;
  std::vector<CellCoord> coords_;         // per point
  std::vector<std::uint32_t> cell_of_;    // per point: its cell number
  std::vector<std::uint64_t> slot_key_;   // hash table: key per slot
  std::vector<std::int32_t> slot_cell_;   // hash table: cell number per slot, -1 empty
  std::vector<CellCoord> cell_coords_;    // per cell
  std::vector<std::uint32_t> start_;      // per cell + 1: first index in indices_
  std::vector<std::uint32_t> indices_;    // point indices grouped by cell
};

}  // namespace bfar::odometry
