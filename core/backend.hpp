// The backend interface: one implementation per instruction set or device.
//
// A Backend is a stateless, thread-safe factory. make_kernel() binds it to one
// validated DetectorConfig and returns a Kernel that owns its scratch memory:
// a Kernel is not thread-safe (one per thread), and once it has seen a scan of
// a given size it runs further scans of that size without allocating.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "bfar/core/detections.hpp"
#include "bfar/core/detector_config.hpp"
#include "bfar/core/scan.hpp"

namespace bfar {

class Kernel {
 public:
  virtual ~Kernel() = default;
  /// Detects on one scan. The view has been validated by the caller
  /// (validate_view, and check_finite for float scans).
  virtual void run(const ScanViewU8& scan, const OutputRequest& request, Detections& out) = 0;
  virtual void run(const ScanViewF32& scan, const OutputRequest& request, Detections& out) = 0;

  /// Detects scans[i] into outs[i] (outs.size() == scans.size()), every view
  /// validated as for run(). The default runs them one by one; a device
  /// backend overrides it to process a whole batch per launch.
  virtual void run_batch(std::span<const ScanViewU8> scans, const OutputRequest& request,
                         std::span<Detections> outs) {
    for (std::size_t i = 0; i < scans.size(); ++i) run(scans[i], request, outs[i]);
  }
  virtual void run_batch(std::span<const ScanViewF32> scans, const OutputRequest& request,
                         std::span<Detections> outs) {
    for (std::size_t i = 0; i < scans.size(); ++i) run(scans[i], request, outs[i]);
  }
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
  /// Why supported() is false (a missing device, a bad device choice), for
  /// error messages; empty when there is nothing more to say.
  virtual std::string unsupported_reason() const { return {}; }
  /// Whether the backend runs on a device that takes a whole batch per launch
  /// (Kernel::run_batch): BatchDetector then hands it every scan at once from
  /// one thread instead of splitting the batch over CPU threads.
  virtual bool batches_on_device() const noexcept { return false; }
  /// A kernel for `config`, which must already be valid.
  virtual std::unique_ptr<Kernel> make_kernel(const DetectorConfig& config) const = 0;
};

}  // namespace bfar
