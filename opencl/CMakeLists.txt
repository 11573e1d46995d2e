# The OpenCL backend, folded into bfar::detector (like the CPU backends) so
# that the registry can list it; no header here is installed. The .cl sources are embedded at build time:
# embed_sources.cmake turns them into one C++ raw string, regenerated when a
# .cl file changes.
set(BFAR_CL_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/kernels/common.cl
  ${CMAKE_CURRENT_SOURCE_DIR}/kernels/detect_u8.cl
  ${CMAKE_CURRENT_SOURCE_DIR}/kernels/tm_u8.cl
  ${CMAKE_CURRENT_SOURCE_DIR}/kernels/detect_f64.cl)
set(BFAR_CL_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/cl_sources.cpp)
string(REPLACE ";" "|" BFAR_CL_SOURCE_LIST "${BFAR_CL_SOURCES}")
add_custom_command(
  OUTPUT ${BFAR_CL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${BFAR_CL_GENERATED} "-DSOURCES=${BFAR_CL_SOURCE_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_sources.cmake
  DEPENDS ${BFAR_CL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_sources.cmake
  COMMENT "Embedding the OpenCL kernel sources"
  VERBATIM)

add_library(bfar_opencl_objects OBJECT
  cl_devices.cpp
  cl_runtime.cpp
  cl_tables.cpp
  opencl_backend.cpp
  ${BFAR_CL_GENERATED})
target_include_directories(bfar_opencl_objects PRIVATE ${BFAR_INCLUDE_ROOT})
# The Khronos headers are third-party: included as system headers.
target_include_directories(bfar_opencl_objects SYSTEM PRIVATE ${OpenCL_INCLUDE_DIRS})
target_compile_definitions(bfar_opencl_objects PRIVATE CL_TARGET_OPENCL_VERSION=120)
bfar_target_defaults(bfar_opencl_objects)
bfar_library_code(bfar_opencl_objects)
target_sources(bfar_detector PRIVATE $<TARGET_OBJECTS:bfar_opencl_objects>)
target_link_libraries(bfar_detector PUBLIC OpenCL::OpenCL)
# Public: apps and tests show and check the OpenCL parts only when built.
target_compile_definitions(bfar_detector PUBLIC BFAR_HAVE_OPENCL=1)
