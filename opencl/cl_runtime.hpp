// The process-wide OpenCL runtime: one context on the chosen device, created
// lazily on first use, and the detector program, built once per context and
// cached (PoCL compiles at first build; its own disk cache is left alone).
#pragma once

#include <string>

#include "bfar/opencl/cl_devices.hpp"

namespace bfar::opencl {

struct Runtime {
  DeviceEntry device;
  cl_context context = nullptr;
  bool fp64 = false;  ///< cl_khr_fp64: the float32 path runs on the device
};

/// The runtime, created on the first call (device from BFAR_OPENCL_DEVICE).
/// Throws BackendError, naming what was asked and what exists, when no
/// device matches or the context or program cannot be made; the failure is
/// remembered and re-thrown on later calls. Thread-safe.
const Runtime& runtime();

/// The detector program for runtime()'s context, built on the first call
/// and cached for the life of the process. Throws BackendError with the
/// build log if it does not compile. `fp64` false gives the program as a
/// device without cl_khr_fp64 gets it (BFAR_FP64=0; also the result on such
/// a device whatever is asked), cached separately.
cl_program program(bool fp64 = true);

/// Builds `source` for rt's device with -cl-std=CL1.2, -D BFAR_FP64=0|1 and
/// `extra_options`; the caller releases the program. Throws BackendError
/// naming the device, its platform, the options, the status and the build
/// log. program() builds kProgramSource with it; tests use it directly to
/// reach the failure path.
cl_program build_program(const Runtime& rt, const char* source, bool fp64,
                         const std::string& extra_options = {});

/// Whether runtime() succeeds; never throws. `why` gets the error otherwise.
bool runtime_available(std::string* why = nullptr) noexcept;

/// How many times this process has built the program (0 or 1 when the cache works).
int program_builds() noexcept;

/// The embedded OpenCL C sources (generated at build time from kernels/*.cl).
extern const char* const kProgramSource;

}  // namespace bfar::opencl
