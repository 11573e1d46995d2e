// Detector: the one entry point for detection on a scan.
//
//   bfar::DetectorConfig config;          // defaults: BFAR, CA, 20 + 2 per side
//   config.scale = 1.0; config.offset = 20.0;
//   bfar::Detector detector(config);      // validates, picks the backend
//   bfar::Detections out;
//   detector.detect(scan.view(), out);    // reuse `out` across scans
//
// Contract: the constructor throws ConfigError for an invalid config and
// BackendError for an unavailable backend. detect() throws InputError for an
// inconsistent view or a non-finite float cell; it allocates nothing once the
// Detector and `out` have seen a scan of the same size. A Detector is not
// thread-safe: use one per thread.
#pragma once

#include <memory>
#include <string_view>

#include "bfar/core/backend.hpp"

namespace bfar {

class Detector {
 public:
  /// Uses active_backend().
  explicit Detector(const DetectorConfig& config, const OutputRequest& request = {});
  /// Uses the backend named `backend` (see find_backend()).
  Detector(const DetectorConfig& config, std::string_view backend,
           const OutputRequest& request = {});
  Detector(const DetectorConfig& config, const Backend& backend,
           const OutputRequest& request = {});

  void detect(const ScanViewU8& scan, Detections& out);
  void detect(const ScanViewF32& scan, Detections& out);

  const DetectorConfig& config() const noexcept { return config_; }
  const Backend& backend() const noexcept { return *backend_; }
  const OutputRequest& request() const noexcept { return request_; }

 private:
  // BatchDetector validates views itself and hands a device backend's kernel
  // whole batches (Kernel::run_batch); nothing else needs the kernel.
  friend class BatchDetector;
  Kernel& kernel() noexcept { return *kernel_; }

  DetectorConfig config_;
  OutputRequest request_;
  const Backend* backend_;
  std::unique_ptr<Kernel> kernel_;
};

}  // namespace bfar
