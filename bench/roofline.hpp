// The roofline peer of the benchmarks: the memory floor a detector cannot
// beat, measured on the same rotated scans.
#pragma once

#include <cstddef>
#include <vector>

namespace bfar::bench {

/// Copies `scan_bytes` bytes from the scan into a buffer and a `mask_bytes`
/// buffer out: what any detector must at least move.
class Roofline {
 public:
  Roofline(std::size_t scan_bytes, std::size_t mask_bytes);
  void run(const void* scan);

 private:
  std::vector<unsigned char> in_, mask_, mask_out_;
};

}  // namespace bfar::bench
