// The OpenCL C API, as this backend uses it: OpenCL 1.2 entry points (so
// that PoCL, Mesa and vendor ICDs all work), and a check that turns an error
// code into a BackendError naming the call.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <string>

#include "bfar/core/error.hpp"

namespace bfar::opencl {

inline void check(cl_int status, const char* what) {
  if (status != CL_SUCCESS)
    throw BackendError(std::string("OpenCL: ") + what + " failed (error " + std::to_string(status) +
                       ")");
}

}  // namespace bfar::opencl
