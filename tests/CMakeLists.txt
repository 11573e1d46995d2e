find_package(GTest REQUIRED)
include(GoogleTest)

# How the suites' own code is optimised (the libraries are never affected).
# Most suites spend their run time in the libraries, or in the bfar process
# they start, and their compile time in GoogleTest's macros: scripts/common.sh
# builds them at -O0 (BFAR_TEST_FLAGS). The suites marked OPTIMIZED, whose
# own loops over scans do the work (synthetic scans, Monte Carlo,
# cell-by-cell comparisons), get BFAR_OPTIMIZED_TEST_FLAGS instead (-O1 in
# both lanes). Measured on 2 cores with every suite at -O0: compile time
# 682 -> 311 CPU-s in Release (from -O3) and 707 -> 348 sanitized (from -O1);
# run time +0 s in Release and +113 s sanitized for the unmarked suites, but
# +68 s and +535 s for the marked ones (sanitized: SyntheticSequence 36 ->
# 134 s, BackendParity 21 -> 165 s, MonteCarlo 42 -> 95 s).
set(BFAR_TEST_FLAGS "" CACHE STRING "Extra compile flags of the test suites not marked OPTIMIZED")
set(BFAR_OPTIMIZED_TEST_FLAGS "" CACHE STRING "Extra compile flags of the suites marked OPTIMIZED")

# bfar_test(<name> [OPTIMIZED] SOURCES ... DEPS ...): one GoogleTest binary,
# registered test by test with ctest.
function(bfar_test name)
  cmake_parse_arguments(ARG "OPTIMIZED" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  bfar_target_defaults(${name})
  bfar_unity_build(${name})
  if(ARG_OPTIMIZED)
    target_compile_options(${name} PRIVATE ${BFAR_OPTIMIZED_TEST_FLAGS})
  else()
    target_compile_options(${name} PRIVATE ${BFAR_TEST_FLAGS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "BFAR_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp")
endfunction()

bfar_test(core_tests
  SOURCES core/config_test.cpp core/window_test.cpp core/domain_test.cpp core/estimator_tables_test.cpp
  DEPS bfar::core)
bfar_test(threshold_math_tests OPTIMIZED
  SOURCES core/threshold_math_test.cpp core/monte_carlo_test.cpp
  DEPS bfar::detector)
set(bfar_row_ops_test)
if(BFAR_HAVE_SIMD)  # the AVX2 and AVX-512 row ops are compiled (cpu/CMakeLists.txt)
  set(bfar_row_ops_test cpu/row_ops_test.cpp)
endif()
bfar_test(detector_tests OPTIMIZED
  SOURCES detector/estimator_test.cpp detector/kstrongest_test.cpp detector/registry_test.cpp
          detector/backend_parity_test.cpp detector/batch_test.cpp cpu/trimmed_sums_test.cpp
          ${bfar_row_ops_test}
  DEPS bfar::detector)
if(BFAR_HAVE_OPENCL)
  bfar_test(opencl_tests SOURCES opencl/opencl_test.cpp DEPS bfar::detector)
endif()
# Always registered: with BFAR_REQUIRE_OPENCL=1 (scripts/test) a build without
# the OpenCL backend fails here instead of passing CI silently.
add_test(NAME opencl_backend_built
         COMMAND ${CMAKE_COMMAND} -DHAVE_OPENCL=${BFAR_HAVE_OPENCL}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/opencl/require_opencl.cmake)
# One file per folder for the suites that grow with it.
include(io/tests.cmake)
include(sim/tests.cmake)
include(odometry/tests.cmake)
include(eval/tests.cmake)
if(BFAR_BUILD_APPS)
  # The command-line contract, run against the built binary.
  find_package(nlohmann_json 3.10 REQUIRED)
  # bfar::detector carries BFAR_HAVE_OPENCL, which picks the OpenCL CLI checks.
  bfar_test(cli_tests SOURCES apps/cli_test.cpp DEPS bfar::detector bfar::io nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_tests PRIVATE BFAR_EXE="$<TARGET_FILE:bfar>"
                                              BFAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_tests bfar)
  bfar_test(cli_odometry_tests SOURCES apps/cli_odometry_test.cpp
    DEPS bfar::sim nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_odometry_tests PRIVATE BFAR_EXE="$<TARGET_FILE:bfar>")
  add_dependencies(cli_odometry_tests bfar)
  # The faults of long runs: Ctrl-C, unwritable --out, full disk, recording, gaps.
  bfar_test(cli_faults_tests SOURCES apps/cli_faults_test.cpp
    DEPS bfar::eval bfar::sim nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_faults_tests PRIVATE BFAR_EXE="$<TARGET_FILE:bfar>")
  add_dependencies(cli_faults_tests bfar)
  # `bfar show`: pictures read back with libpng; the real clips of ../shared when present.
  find_package(PNG REQUIRED)
  bfar_test(cli_show_tests SOURCES apps/cli_show_test.cpp DEPS PNG::PNG nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_show_tests PRIVATE BFAR_EXE="$<TARGET_FILE:bfar>"
                                                    BFAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_show_tests bfar)
endif()

# A consumer project through find_package(bfar) (after an install of this
# build) and through add_subdirectory (bfar's sources, only what it links):
# the package config finds every dependency and the targets carry C++20.
foreach(mode find_package add_subdirectory)
  add_test(NAME consumer_${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DBFAR_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DBFAR_BINARY_DIR=${PROJECT_BINARY_DIR}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  # COST: ctest starts the costliest tests first when it has no timings of
  # its own (a fresh clone), so these two (20 and 50 s on 2 cores, mostly
  # one configure and build each) overlap the suites instead of running
  # last, alone.
  set_tests_properties(consumer_${mode} PROPERTIES TIMEOUT 900 LABELS consumer COST 1000)
endforeach()

# The benchmark's input has real statistics; its naive peer detects what the library detects.
if(TARGET bfar_bench)
  bfar_test(bench_tests SOURCES bench/input_scans_test.cpp bench/naive_detector_test.cpp
            bench/recorded_input_test.cpp
            DEPS bfar::bench)
  target_compile_definitions(bench_tests PRIVATE BFAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
