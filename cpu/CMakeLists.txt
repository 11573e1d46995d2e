# Vectorized kernels. Each ISA's code lives in its own translation units,
# compiled with target pragmas (no global -m flags, so no AVX instruction
# can leak into baseline code through shared inline functions), and is
# folded into bfar::kernels so that the backend registry can list it.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(BFAR_X86 ON)
endif()
option(BFAR_WITH_SIMD "Build the AVX2 and AVX-512 backends (x86-64 only)" ${BFAR_X86})

if(BFAR_WITH_SIMD AND BFAR_X86)
  add_library(bfar_simd OBJECT
    cpu_features.cpp
    simd_kernel.cpp
    avx2_rows.cpp
    avx512_rows.cpp)
  target_include_directories(bfar_simd PRIVATE ${BFAR_INCLUDE_ROOT})
  bfar_target_defaults(bfar_simd)
  target_sources(bfar_kernels PRIVATE $<TARGET_OBJECTS:bfar_simd>)
  target_compile_definitions(bfar_kernels PRIVATE BFAR_HAVE_SIMD=1)
endif()

# The multi-core batch executor (oneTBB).
find_package(TBB REQUIRED)
bfar_library(cpu SOURCES batch.cpp DEPS bfar::kernels TBB::tbb)
