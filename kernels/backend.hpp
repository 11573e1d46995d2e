// The backend interface: one implementation per instruction set or device.
//
// A Backend is a stateless, thread-safe factory. make_kernel() binds it to one
// validated DetectorConfig and returns a Kernel that owns its scratch memory:
// a Kernel is not thread-safe (one per thread), and once it has seen a scan of
// a given size it runs further scans of that size without allocating.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "bfar/kernels/detections.hpp"
#include "bfar/kernels/detector_config.hpp"
#include "bfar/kernels/scan.hpp"

namespace bfar {

class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Detects on one scan. The view has been validated by the caller
  /// (validate_view, and check_finite for float scans).
  virtual void run(const ScanViewU8& scan, const OutputRequest& request, Detections& out) = 0;
  virtual void run(const ScanViewF32& scan, const OutputRequest& request, Detections& out) = 0;
};

class Backend {
 public:
  virtual ~Backend() = default;
  /// Short name used by BFAR_BACKEND and the CLI: "scalar", "avx2", ...
  virtual std::string_view name() const noexcept = 0;
  /// One line for humans (instruction set, device).
  virtual std::string describe() const = 0;
  /// Whether this machine can run it (CPU features, a device present).
  virtual bool supported() const noexcept = 0;
  /// A kernel for `config`, which must already be valid.
  virtual std::unique_ptr<Kernel> make_kernel(const DetectorConfig& config) const = 0;
};

}  // namespace bfar
