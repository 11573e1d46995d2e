#include "bfar/odometry/spatial_hash.hpp"

#include <algorithm>

namespace bfar::odometry {

namespace {

std::uint64_t mix(std::uint64_t key) noexcept {
  // Fibonacci hashing after a xor-shift, so neighbouring cells spread out.
  key ^= key >> 29;
  return key * 0x9E3779B97F4A7C15ull;
}

}  // namespace

std::size_t SpatialHash::slot_of(std::uint64_t key) const noexcept {
  // Linear probing; the table is at most half full, so this terminates at
  // the key's slot or at an empty one (a power-of-two size: the mask).
  const std::size_t mask = slot_key_.size() - 1;
  std::size_t slot = static_cast<std::size_t>(mix(key) >> 32) & mask;
  while (slot_cell_[slot] >= 0 && slot_key_[slot] != key) slot = (slot + 1) & mask;
  return slot;
}

std::int32_t SpatialHash::cell_number(std::int32_t ix, std::int32_t iy) const noexcept {
  if (slot_key_.empty()) return -1;
  return slot_cell_[slot_of(key_of({ix, iy}))];
}

std::span<const std::uint32_t> SpatialHash::points_in(std::int32_t ix,
                                                      std::int32_t iy) const noexcept {
  const std::int32_t cell = cell_number(ix, iy);
  if (cell < 0) return {};
  return cell_points(static_cast<std::size_t>(cell));
}

// The table holds cells, not points, at most half full: it starts at
// kMinSlots and doubles when a new cell would fill it past half, so that it
// stays as small as the cloud's cells (hundreds for a scan's thousands of
// points in 3 m cells) and lookups stay in the L1 cache. A build clears the
// table it has; once it has grown for the most cells seen, builds allocate
// nothing.
void SpatialHash::grow() {
  const std::size_t capacity = std::max<std::size_t>(kMinSlots, 2 * slot_cell_.size());
  slot_key_.assign(capacity, 0);
  slot_cell_.assign(capacity, -1);
  for (std::size_t c = 0; c < cell_coords_.size(); ++c) {
    const std::uint64_t key = key_of(cell_coords_[c]);
    const std::size_t slot = slot_of(key);
    slot_key_[slot] = key;
    slot_cell_[slot] = static_cast<std::int32_t>(c);
  }
}

void SpatialHash::index_coords() {
  const std::size_t n = coords_.size();
  cell_coords_.clear();
  if (slot_cell_.empty()) {
    grow();
  } else {
    std::fill(slot_cell_.begin(), slot_cell_.end(), -1);
  }
  cell_of_.resize(n);
  // Consecutive points often share a cell (a scan's detections come ray by
  // ray, in range order): the last cell is kept, and only a change of cell
  // is looked up.
  std::uint64_t last_key = 0;
  std::uint32_t last_cell = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t key = key_of(coords_[i]);
    if (i > 0 && key == last_key) {
      cell_of_[i] = last_cell;
      continue;
    }
    std::size_t slot = slot_of(key);
    if (slot_cell_[slot] < 0) {
      if (2 * (cell_coords_.size() + 1) > slot_cell_.size()) {
        grow();
        slot = slot_of(key);
      }
      slot_key_[slot] = key;
      slot_cell_[slot] = static_cast<std::int32_t>(cell_coords_.size());
      cell_coords_.push_back(coords_[i]);
    }
    last_key = key;
    last_cell = static_cast<std::uint32_t>(slot_cell_[slot]);
    cell_of_[i] = last_cell;
  }
  // Counting sort of the points by cell (stable: input order inside a cell).
  const std::size_t cells = cell_coords_.size();
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start_[cell_of_[i] + 1];
  for (std::size_t k = 0; k < cells; ++k) start_[k + 1] += start_[k];
  indices_.resize(n);
  // cell_of_ is reused as the per-point destination to avoid another buffer.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t cell = cell_of_[i];
    cell_of_[i] = start_[cell]++;
  }
  for (std::size_t i = 0; i < n; ++i) indices_[cell_of_[i]] = static_cast<std::uint32_t>(i);
  // start_[k] now holds the end of cell k: shift back to the starts.
  for (std::size_t k = cells; k > 0; --k) start_[k] = start_[k - 1];
  start_[0] = 0;
}

}  // namespace bfar::odometry
