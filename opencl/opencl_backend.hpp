// The OpenCL backend (docs/architecture.md, *The exactness contract*): uint8 masks bit-identical to
// the scalar oracle via host-built integer tables (or, for the full windows of raw CA, GO and SO on
// an fp64 device, the reference expression itself in double), float32 in double on the device.
//
// - Never chosen automatically: it is last in the registry, after scalar,
//   and runs only when named (BFAR_BACKEND=opencl, find_backend("opencl"),
//   --backend opencl). Single scans pay a launch and two buffer maps; batches
//   (BatchDetector) go through one run_batch() launch per batch.
// - The context is created lazily on first use, on the device named by
//   BFAR_OPENCL_DEVICE (an index into the flattened platform/device list, or
//   a case-insensitive substring of the device name; unset: the first one).
//   The program is built once per process; a kernel's device buffers are
//   kept across calls (grown, never shrunk).
// - Threshold and noise maps, when requested, are computed on the host with
//   the scalar reference rows (they are diagnostics); the mask and points
//   always come from the device.
// - A device without cl_khr_fp64 runs float32 scans on the host reference
//   (the scalar kernel) instead; uint8 scans never need double (without it,
//   detect_u8 keeps to its integer tables).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bfar/core/backend.hpp"

namespace bfar::opencl {

/// The registry entry.
const Backend& opencl_backend();

struct DeviceInfo {
  int index = 0;  ///< what BFAR_OPENCL_DEVICE accepts
  std::string name;
  std::string type;  ///< cpu, gpu, accelerator, other
};
struct PlatformInfo {
  std::string name;
  std::vector<DeviceInfo> devices;
};

/// Every platform with its devices (empty when OpenCL finds none). Never throws
/// for a missing ICD.
std::vector<PlatformInfo> platforms();

/// Device time of the last call, from OpenCL profiling events (milliseconds).
struct Profile {
  double upload_ms = 0.0;    ///< host -> device writes (scan data and row descriptors)
  double kernel_ms = 0.0;    ///< detector launches
  double download_ms = 0.0;  ///< mask reads
  double wall_ms = 0.0;      ///< first enqueue to last completion, host clock
};

/// The backend's kernel, for tests and measurements that need its profile.
class OpenClKernel : public Kernel {
 public:
  virtual const Profile& last_profile() const noexcept = 0;
  /// The device this kernel runs on.
  virtual std::string device_name() const = 0;
  /// Whether float32 scans run on the device (cl_khr_fp64), not the host reference.
  virtual bool float_on_device() const noexcept = 0;
};

/// A kernel for a valid `config`; throws BackendError when OpenCL is unavailable.
/// `allow_fp64` false makes it behave as on a device without cl_khr_fp64 (the
/// program built with BFAR_FP64=0, float32 scans on the host reference): the
/// tests' way to that path on a device that has fp64.
std::unique_ptr<OpenClKernel> make_opencl_kernel(const DetectorConfig& config,
                                                 bool allow_fp64 = true);

/// Program builds so far in this process (1 after first use: it is cached).
int program_builds() noexcept;
/// Device buffers created so far in this process (reuse keeps it constant).
long long buffer_allocations() noexcept;

}  // namespace bfar::opencl
