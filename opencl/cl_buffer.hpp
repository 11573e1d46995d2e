// A device buffer that is kept across calls: grown when a call needs more,
// never shrunk, so a kernel that has seen a batch of a given size runs
// further batches of that size without allocating device memory.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <utility>

#include "bfar/opencl/cl_api.hpp"

namespace bfar::opencl {

/// clCreateBuffer calls made by this process (tests check buffer reuse).
inline std::atomic<long long>& buffer_counter() noexcept {
  static std::atomic<long long> count{0};
  return count;
}

class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  ~DeviceBuffer() { release(); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;

  /// At least `bytes` (>= 1) of device memory; the contents are lost on growth.
  cl_mem ensure(cl_context context, std::size_t bytes, cl_mem_flags flags) {
    if (bytes == 0) bytes = 1;
    if (mem_ != nullptr && bytes <= capacity_) return mem_;
    release();
    // Grow geometrically so that slowly growing batches reallocate rarely.
    const std::size_t size = std::max(bytes, capacity_ + capacity_ / 2);
    cl_int status = CL_SUCCESS;
    mem_ = clCreateBuffer(context, flags, size, nullptr, &status);
    check(status, "clCreateBuffer");
    buffer_counter().fetch_add(1, std::memory_order_relaxed);
    capacity_ = size;
    return mem_;
  }
  cl_mem get() const noexcept { return mem_; }

 private:
  void release() noexcept {
    if (mem_ != nullptr) clReleaseMemObject(mem_);
    mem_ = nullptr;
  }
  cl_mem mem_ = nullptr;
  std::size_t capacity_ = 0;
};

}  // namespace bfar::opencl
