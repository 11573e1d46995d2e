# cmake -DHAVE_OPENCL=ON|OFF -P require_opencl.cmake: fails when the
# environment requires OpenCL (BFAR_REQUIRE_OPENCL=1) and it was not built.
if("$ENV{BFAR_REQUIRE_OPENCL}" STREQUAL "1" AND NOT HAVE_OPENCL)
  message(FATAL_ERROR "BFAR_REQUIRE_OPENCL=1 but bfar was built without the OpenCL backend "
                      "(install ocl-icd-opencl-dev opencl-headers pocl-opencl-icd, or set "
                      "BFAR_WITH_OPENCL=ON to make configuration fail instead)")
endif()
message(STATUS "OpenCL backend built: ${HAVE_OPENCL}")
