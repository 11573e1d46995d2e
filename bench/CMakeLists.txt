# Benchmark cases shared by the Google Benchmark suites and `bfar bench`: a
# library of the project's own programs, neither installed nor exported (so a
# consumer of the package never needs Google Benchmark). The PUBLIC_HEADERS
# list is what those programs may include; capture_reporter.hpp is private to
# the library. The input scans come from the simulator (bfar::sim).
find_package(benchmark REQUIRED)
bfar_library(bench INTERNAL SOURCES
  capture_reporter.cpp
  cases.cpp
  machine.cpp
  naive_detector.cpp
  input_scans.cpp
  report.cpp
  roofline.cpp
  suite.cpp
  system_info.cpp
  PUBLIC_HEADERS
  bench.hpp
  cases.hpp
  machine.hpp
  naive_detector.hpp
  input_scans.hpp
  report.hpp
  roofline.hpp
  suite.hpp
  system_info.hpp
  DEPS bfar::detector bfar::io bfar::sim benchmark::benchmark)
# Record the build flags in the benchmark's machine description.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bfar_build_type)
target_compile_definitions(bfar_bench PRIVATE
  "BFAR_BENCH_BUILD=\"${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bfar_build_type}} $<JOIN:$<TARGET_PROPERTY:bfar_bench,COMPILE_OPTIONS>, >\"")

if(NOT BFAR_BUILD_BENCH)
  return()
endif()
add_executable(bfar_benchmarks benchmarks_main.cpp)
target_link_libraries(bfar_benchmarks PRIVATE bfar::bench)
bfar_target_defaults(bfar_benchmarks)

# Odometry throughput (single-threaded scans/s and the stage breakdown).
add_executable(bfar_odometry_benchmarks odometry_benchmarks.cpp)
target_link_libraries(bfar_odometry_benchmarks PRIVATE bfar::odometry bfar::sim bfar::eval
                      benchmark::benchmark)
bfar_target_defaults(bfar_odometry_benchmarks)
