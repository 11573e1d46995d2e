# libFuzzer targets, one per parser of outside input (docs/architecture.md,
# "Sanitizers and fuzzing"), built with the sanitizers of
# cmake/bfar_sanitizers.cmake on the same library objects as the tests. Each
# is also a ctest test: a short run from the seeds make_seeds writes
# (BFAR_FUZZ_SECONDS each, label "fuzz").
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)  # png_crc.hpp
set(BFAR_FUZZ_SECONDS 15 CACHE STRING "Seconds of each fuzz target's ctest run")

add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE bfar::io)
bfar_target_defaults(make_seeds)
add_test(NAME fuzz_seeds COMMAND make_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set_tests_properties(fuzz_seeds PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)

# bfar_fuzz(<name> DEPS ... [SOURCES ...]): fuzz_<name> from fuzz_<name>.cpp.
function(bfar_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${target}.cpp ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  bfar_target_defaults(${target})
  add_test(NAME ${target}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${target}> ${name}
                   ${CMAKE_CURRENT_BINARY_DIR}/seeds ${CMAKE_CURRENT_BINARY_DIR}/work/${name}
                   ${BFAR_FUZZ_SECONDS})
  set_tests_properties(${target} PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz
                                            TIMEOUT 300)
endfunction()

bfar_fuzz(oxford_png DEPS bfar::io ZLIB::ZLIB)
bfar_fuzz(png_gray DEPS bfar::io ZLIB::ZLIB)
bfar_fuzz(dataset_scan DEPS bfar::io ZLIB::ZLIB)
bfar_fuzz(scan_file DEPS bfar::io ZLIB::ZLIB)
bfar_fuzz(any_scan DEPS bfar::io ZLIB::ZLIB)
bfar_fuzz(npy DEPS bfar::io)
bfar_fuzz(ground_truth DEPS bfar::io)
bfar_fuzz(scan_index DEPS bfar::io)
bfar_fuzz(trajectory DEPS bfar::eval)
bfar_fuzz(detector_options SOURCES ${PROJECT_SOURCE_DIR}/apps/detector_options.cpp
          DEPS bfar::detector bfar::odometry CLI11::CLI11)
