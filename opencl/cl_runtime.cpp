#include "bfar/opencl/cl_runtime.hpp"

#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <string>

namespace bfar::opencl {
namespace {

std::atomic<int> g_builds{0};

bool has_extension(cl_device_id device, const std::string& name) {
  std::size_t size = 0;
  if (clGetDeviceInfo(device, CL_DEVICE_EXTENSIONS, 0, nullptr, &size) != CL_SUCCESS) return false;
  std::string text(size, '\0');
  if (clGetDeviceInfo(device, CL_DEVICE_EXTENSIONS, size, text.data(), nullptr) != CL_SUCCESS)
    return false;
  // The returned size counts the terminating NUL; names are space separated.
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return (" " + text + " ").find(" " + name + " ") != std::string::npos;
}

std::string build_log(cl_program program, cl_device_id device) {
  std::size_t size = 0;
  clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
  std::string log(size, '\0');
  clGetProgramBuildInfo(program, device, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
  return log;
}

Runtime create() {
  const auto devices = list_devices();
  const char* spec = std::getenv("BFAR_OPENCL_DEVICE");
  Runtime rt;
  rt.device = choose_device(devices, spec == nullptr ? "" : spec);
  cl_int status = CL_SUCCESS;
  const cl_context_properties props[] = {
      CL_CONTEXT_PLATFORM, reinterpret_cast<cl_context_properties>(rt.device.platform_id), 0};
  rt.context = clCreateContext(props, 1, &rt.device.id, nullptr, nullptr, &status);
  check(status, ("clCreateContext on '" + rt.device.name + "'").c_str());
  rt.fp64 = has_extension(rt.device.id, "cl_khr_fp64");
  return rt;
}

struct Holder {
  std::once_flag once;
  Runtime runtime;
  std::exception_ptr error;
  // Index 1: the program with the device's fp64 code; 0: built as for a
  // device without it (BFAR_FP64=0).
  std::once_flag program_once[2];
  cl_program program[2] = {nullptr, nullptr};
  std::exception_ptr program_error[2];
};

Holder& holder() {
  // Never destroyed: kernels may outlive static destruction order.
  static Holder* const h = new Holder;
  return *h;
}

}  // namespace

cl_program build_program(const Runtime& rt, const char* source, bool fp64,
                         const std::string& extra_options) {
  cl_int status = CL_SUCCESS;
  cl_program p = clCreateProgramWithSource(rt.context, 1, &source, nullptr, &status);
  check(status, "clCreateProgramWithSource");
  // Contraction is forbidden in the sources (#pragma OPENCL FP_CONTRACT OFF).
  std::string options = std::string("-cl-std=CL1.2 -D BFAR_FP64=") + (fp64 ? "1" : "0");
  if (!extra_options.empty()) options += " " + extra_options;
  status = clBuildProgram(p, 1, &rt.device.id, options.c_str(), nullptr, nullptr);
  if (status != CL_SUCCESS) {
    std::string log = build_log(p, rt.device.id);
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    clReleaseProgram(p);
    throw BackendError("OpenCL: building the detector program for '" + rt.device.name + "' (" +
                       rt.device.platform + ") with options '" + options + "' failed (status " +
                       std::to_string(status) + "); build log:\n" +
                       (log.empty() ? std::string("(empty)") : log));
  }
  return p;
}

const Runtime& runtime() {
  Holder& h = holder();
  std::call_once(h.once, [&h] {
    try {
      h.runtime = create();
    } catch (...) {
      h.error = std::current_exception();
    }
  });
  if (h.error) std::rethrow_exception(h.error);
  return h.runtime;
}

cl_program program(bool fp64) {
  const Runtime& rt = runtime();
  Holder& h = holder();
  const int v = fp64 && rt.fp64 ? 1 : 0;
  std::call_once(h.program_once[v], [&h, &rt, v] {
    try {
      g_builds.fetch_add(1, std::memory_order_relaxed);
      h.program[v] = build_program(rt, kProgramSource, v == 1);
    } catch (...) {
      h.program_error[v] = std::current_exception();
    }
  });
  if (h.program_error[v]) std::rethrow_exception(h.program_error[v]);
  return h.program[v];
}

bool runtime_available(std::string* why) noexcept {
  try {
    runtime();
    return true;
  } catch (const std::exception& e) {
    if (why != nullptr) {
      try {
        *why = e.what();
      } catch (...) {
      }
    }
  } catch (...) {
  }
  return false;
}

int program_builds() noexcept { return g_builds.load(std::memory_order_relaxed); }

}  // namespace bfar::opencl
