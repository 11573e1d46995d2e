cmake_minimum_required(VERSION 3.22)
project(bfar VERSION 0.1.0 DESCRIPTION "Bounded false-alarm-rate radar detection and odometry"
        LANGUAGES CXX)

option(BFAR_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(BFAR_BUILD_APPS "Build the bfar command line" ${PROJECT_IS_TOP_LEVEL})
option(BFAR_BUILD_BENCH "Build the Google Benchmark suites (bfar_benchmarks, bfar_odometry_benchmarks)"
       ${PROJECT_IS_TOP_LEVEL})
option(BFAR_BUILD_PYTHON "Build the Python extension bfar._bfar (python/, needs nanobind)" OFF)
option(BFAR_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(BFAR_UNITY_BUILD "Compile each target as unity sources of up to 8 files (build time only)" ON)
set(BFAR_WITH_OPENCL AUTO CACHE STRING "Build the OpenCL backend: AUTO (when OpenCL is found), ON, OFF")
set_property(CACHE BFAR_WITH_OPENCL PROPERTY STRINGS AUTO ON OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(cmake/bfar_helpers.cmake)
include(cmake/bfar_sanitizers.cmake)

# Headers live beside their sources and are included as "bfar/<folder>/x.hpp":
# the build tree gets include/bfar/<folder> links to the source folders.
set(BFAR_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${BFAR_INCLUDE_ROOT}/bfar)
foreach(folder core detector cpu opencl io sim odometry eval bench apps)
  if(NOT EXISTS ${BFAR_INCLUDE_ROOT}/bfar/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${BFAR_INCLUDE_ROOT}/bfar/${folder} SYMBOLIC)
  endif()
endforeach()

add_subdirectory(core)
add_subdirectory(detector)
add_subdirectory(cpu)
# OpenCL: AUTO builds it when find_package(OpenCL) succeeds, ON requires it.
set(BFAR_HAVE_OPENCL OFF)
if(NOT BFAR_WITH_OPENCL STREQUAL "OFF")
  if(BFAR_WITH_OPENCL STREQUAL "ON")
    find_package(OpenCL REQUIRED)
  else()
    find_package(OpenCL)
  endif()
  if(OpenCL_FOUND)
    set(BFAR_HAVE_OPENCL ON)
    add_subdirectory(opencl)
  endif()
endif()
message(STATUS "bfar: OpenCL backend ${BFAR_HAVE_OPENCL}")
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(odometry)
add_subdirectory(eval)
# The benchmark cases are a library of the CLI (`bfar bench`) and of the suites.
if(BFAR_BUILD_BENCH OR BFAR_BUILD_APPS)
  add_subdirectory(bench)
endif()
if(BFAR_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(BFAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(BFAR_BUILD_TESTS OR BFAR_BUILD_FUZZ)
  enable_testing()
endif()
if(BFAR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(BFAR_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# find_package(bfar) after install.
include(CMakePackageConfigHelpers)
install(EXPORT bfarTargets NAMESPACE bfar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bfar)
configure_package_config_file(cmake/bfarConfig.cmake.in ${PROJECT_BINARY_DIR}/bfarConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bfar)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bfarConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/bfarConfig.cmake ${PROJECT_BINARY_DIR}/bfarConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bfar)
