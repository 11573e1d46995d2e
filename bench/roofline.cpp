#include "bfar/bench/roofline.hpp"

#include <benchmark/benchmark.h>

#include <cstring>

namespace bfar::bench {

Roofline::Roofline(std::size_t scan_bytes, std::size_t mask_bytes)
    : in_(scan_bytes), mask_(mask_bytes, 0), mask_out_(mask_bytes) {}

void Roofline::run(const void* scan) {
  std::memcpy(in_.data(), scan, in_.size());
  std::memcpy(mask_out_.data(), mask_.data(), mask_.size());
  benchmark::DoNotOptimize(in_.data());
  benchmark::DoNotOptimize(mask_out_.data());
  benchmark::ClobberMemory();
}

}  // namespace bfar::bench
