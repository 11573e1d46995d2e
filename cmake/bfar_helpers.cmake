# Shared target settings: warnings, no floating-point contraction (so every
# backend evaluates T = a*Z + b with the same roundings), include layout.
function(bfar_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -ffp-contract=off)
  # GCC 12 reports -Wrestrict false positives inside libstdc++'s
  # operator+(const char*, std::string&&) at -O2 (GCC bugs 105329, 105651).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(BFAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# bfar_unity_build(<target>): compile the target's sources as unity
# sources of up to 8 files each (BFAR_UNITY_BUILD, on by default). Why: the
# header-only libraries cost more than the code. CLI11 2.1 instantiates its
# validators and parsers in every file that includes it (~10 s a file at
# -O2, 48 s under the sanitizers), and GoogleTest, nlohmann-json and Eigen
# are parsed again by each of ~60 test files; the CLI's 29 files went from
# 447 to 114 s of compile time. The price: file-local names must be unique
# within a target (one shared definition instead of copies), which the
# unity build checks at compile time.
function(bfar_unity_build target)
  if(BFAR_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# Extra compile flags, after the build type's, of the libraries (with the
# backends' objects) and of the CLI's own code. The sanitizer lane
# (scripts/common.sh) builds the libraries at -O2, where the suites spend
# their run time (loops vectorised, the sanitizers' checks a vector at a
# time: the grid and CLI odometry tests ran 4-9x faster than at -O1), and
# the CLI at -O0 (CLI11's templates; the CLI's work is the libraries').
set(BFAR_LIBRARY_FLAGS "" CACHE STRING "Extra compile flags of the libraries")
set(BFAR_CLI_FLAGS "" CACHE STRING "Extra compile flags of the bfar command line's own code")

# bfar_library_code(<target>): what a library's code (bfar_library, the
# backends' object libraries) is compiled with beyond the defaults: the
# fuzzers' coverage (sanitizer lane) and BFAR_LIBRARY_FLAGS.
function(bfar_library_code target)
  target_compile_options(${target} PRIVATE ${BFAR_FUZZ_COVERAGE} ${BFAR_LIBRARY_FLAGS})
endfunction()

# bfar_library(<folder> [INTERNAL] SOURCES ... [PUBLIC_HEADERS ...] [DEPS ...]
#              [PRIVATE_DEPS ...]):
# the static library bfar_<folder>, exported as bfar::<folder>, built as C++20
# for its consumers too, with only the listed PUBLIC_HEADERS installed as
# include/bfar/<folder>/*.hpp (internal headers stay in the source tree). A
# header in a subfolder ("grid/spec.hpp") keeps it: include/bfar/<folder>/grid/,
# the path it is included by in the build tree too.
# INTERNAL: a library of the project's own programs (the CLI's benchmark
# cases), neither installed nor exported.
function(bfar_library folder)
  cmake_parse_arguments(ARG "INTERNAL" "" "SOURCES;PUBLIC_HEADERS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target bfar_${folder})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(bfar::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder} OUTPUT_NAME bfar_${folder})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${BFAR_INCLUDE_ROOT}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  bfar_target_defaults(${target})
  bfar_unity_build(${target})
  bfar_library_code(${target})
  if(ARG_INTERNAL)
    return()
  endif()
  install(TARGETS ${target} EXPORT bfarTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(header ${ARG_PUBLIC_HEADERS})
    get_filename_component(subfolder ${header} DIRECTORY)
    install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bfar/${folder}/${subfolder})
  endforeach()
endfunction()
