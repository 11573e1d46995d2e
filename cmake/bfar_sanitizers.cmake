# The sanitizer lane and the fuzz targets (docs/architecture.md, "Sanitizers
# and fuzzing"): every target of the build, libraries included, is compiled
# with AddressSanitizer and UndefinedBehaviorSanitizer, and any report ends
# the process (-fno-sanitize-recover=all), so a test or fuzz run fails on it.
option(BFAR_SANITIZE "Build everything with ASan + UBSan, reports fatal (the sanitizer lane)" OFF)
option(BFAR_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; implies BFAR_SANITIZE)" OFF)

if(BFAR_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BFAR_BUILD_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(BFAR_SANITIZE ON CACHE BOOL "" FORCE)
endif()

if(BFAR_SANITIZE)
  set(BFAR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                           -fno-omit-frame-pointer)
  add_compile_options(${BFAR_SANITIZER_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  if(BFAR_BUILD_FUZZ)
    # Coverage feedback in the libraries (bfar_library and the backends'
    # objects add it), so the fuzz targets of fuzz/ link against the same
    # objects the tests use (one build serves both). The suites and the CLI
    # are not fuzzed and go without: it costs ~10 % of compile and run time.
    set(BFAR_FUZZ_COVERAGE -fsanitize=fuzzer-no-link)
  endif()
  # Eigen picks its aligned allocator by a macro: GCC's ASan defines
  # __SANITIZE_ADDRESS__, under which Eigen's Memory.h sets
  # EIGEN_MALLOC_ALREADY_ALIGNED to 0 (its own over-allocating scheme), while
  # Debian's prebuilt libceres was compiled with 1 (plain malloc/free). A block
  # Ceres allocates and our code frees (ceres::GradientChecker's Jacobians,
  # Costs.AnalyticJacobiansMatchNumericDifferentiation) then goes to the wrong
  # free: ASan reports a heap-buffer-overflow in handmade_aligned_free. Use the
  # library's choice everywhere (x86-64 glibc malloc is 16-byte aligned, which
  # is Eigen's default alignment here).
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
