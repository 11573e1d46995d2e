# Shared by scripts/run and scripts/test: install what bfar needs on a Debian
# machine, then configure and build it in Release. Source it; don't run it.
set -euo pipefail

BFAR_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BFAR_BUILD=${BFAR_BUILD:-$BFAR_ROOT/build}

# Debian packages: compiler and CMake, libpng, CLI11, nlohmann-json, oneTBB,
# GoogleTest and Google Benchmark, OpenCL (the ICD loader and headers, and
# PoCL as the CPU device that tests and CI run the OpenCL backend on), Eigen
# and Ceres (odometry), OpenMPI (cluster grid search) and matplotlib (the
# plots `bfar odometry`, `bfar grid` and `bfar experiments` write); python3-dev
# and python3-venv for the Python package (scripts/test builds and tests it);
# clang and its sanitizer and libFuzzer runtimes for scripts/test's sanitizer
# lane and fuzz runs, and lld, its linker (bfar_sanitizer_lane below).
BFAR_PACKAGES=(g++ cmake make libpng-dev libcli11-dev nlohmann-json3-dev libtbb-dev libgtest-dev
               libbenchmark-dev pocl-opencl-icd ocl-icd-opencl-dev opencl-headers
               opencl-clhpp-headers clinfo libeigen3-dev libceres-dev libopenmpi-dev openmpi-bin
               python3 python3-matplotlib python3-numpy python3-dev python3-venv
               clang libclang-rt-14-dev lld)

bfar_install_packages() {
  local missing=() pkg
  for pkg in "${BFAR_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" ||
      missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    echo "bfar needs these Debian packages; install them, then run this again:" >&2
    echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
  echo "Installing ${missing[*]} ..."
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The suites' own code is built at -O0 (BFAR_TEST_FLAGS, tests/CMakeLists.txt):
# their run time is the libraries', which stay at -O3; those whose own loops
# do the work are marked OPTIMIZED there and built at -O1. Extra arguments go
# to the CMake configure step.
bfar_build() {
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  cmake -S "$BFAR_ROOT" -B "$BFAR_BUILD" -DCMAKE_BUILD_TYPE=Release -DBFAR_WERROR=$werror \
    -DBFAR_BUILD_TESTS=ON -DBFAR_TEST_FLAGS=-O0 -DBFAR_OPTIMIZED_TEST_FLAGS=-O1 "$@" >/dev/null
  cmake --build "$BFAR_BUILD" --parallel "$(nproc)"
}

# The Python package: a virtual environment under the build folder with the
# build and test requirements of pyproject.toml (Python packages never go into
# the system); scripts/test hands its python to the CMake build.
BFAR_VENV=${BFAR_VENV:-$BFAR_BUILD/python-venv}

bfar_python_venv() {
  [ -x "$BFAR_VENV/bin/python" ] || /usr/bin/python3 -m venv "$BFAR_VENV"
  local requires
  requires=$("$BFAR_VENV/bin/python" -c 'import sys, tomllib
p = tomllib.load(open(sys.argv[1], "rb"))
print(" ".join(p["build-system"]["requires"] + p["project"]["optional-dependencies"]["test"]))' \
    "$BFAR_ROOT/pyproject.toml")
  # shellcheck disable=SC2086  # one word per requirement
  "$BFAR_VENV/bin/pip" install --quiet --disable-pip-version-check $requires
}

# Installs the package into BFAR_VENV from the C++ build folder itself, so the
# libraries are not built twice: scikit-build-core reconfigures $BFAR_BUILD
# with the extension on and the folder's tests, apps and benchmarks kept (the
# wheel build's defaults turn them off), then builds only what changed.
bfar_python_install() {
  local generator
  generator=$(sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' "$BFAR_BUILD/CMakeCache.txt" 2>/dev/null)
  CMAKE_GENERATOR=${generator:-Unix Makefiles} CMAKE_BUILD_PARALLEL_LEVEL=$(nproc) \
    "$BFAR_VENV/bin/pip" install --quiet --disable-pip-version-check --no-build-isolation \
    --no-deps --config-settings=build-dir="$BFAR_BUILD" --config-settings=cmake.define.BFAR_BUILD_TESTS=ON \
    --config-settings=cmake.define.BFAR_BUILD_APPS=ON --config-settings=cmake.define.BFAR_BUILD_BENCH=ON "$BFAR_ROOT"
}

# The sanitizer lane (docs/architecture.md, "Sanitizers and fuzzing"): a
# second build folder, clang with ASan + UBSan (reports fatal) on every
# target and libFuzzer's coverage on the libraries, so the same objects serve
# the C++ suites and the fuzz targets. Built only as far as the tests need:
# no benchmark suites (bfar_benchmarks: timings, no assertions), no Python
# extension (an uninstrumented python3 cannot load an ASan-built module
# without LD_PRELOADing the runtime, and the interpreter's own allocations
# would drown LeakSanitizer; pytest runs in the Release lane). The suites
# are built at -O0 (BFAR_TEST_FLAGS; those marked OPTIMIZED at -O1), the
# libraries at -O2 (BFAR_LIBRARY_FLAGS: where the suites spend their run
# time, loops vectorised), the CLI's own code at -O0 (BFAR_CLI_FLAGS:
# CLI11's templates; its work is the libraries'). Debug information is line
# tables only (what the sanitizers' stack traces print; full -g costs a
# quarter more compile time), linked with lld. ccache is used when
# installed.
BFAR_SAN_BUILD=${BFAR_SAN_BUILD:-$BFAR_ROOT/build-san}

bfar_sanitizer_build() {
  local werror=OFF launcher=()
  [ "${CI:-}" = "true" ] && werror=ON
  command -v ccache >/dev/null &&
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  cmake -S "$BFAR_ROOT" -B "$BFAR_SAN_BUILD" -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
    -DBFAR_LIBRARY_FLAGS=-O2 -DBFAR_CLI_FLAGS=-O0 -DBFAR_TEST_FLAGS=-O0 -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld \
    -DBFAR_WERROR=$werror -DBFAR_BUILD_TESTS=ON -DBFAR_BUILD_FUZZ=ON -DBFAR_BUILD_BENCH=OFF \
    -DBFAR_BUILD_PYTHON=OFF -DBFAR_FUZZ_SECONDS="${BFAR_FUZZ_SECONDS:-15}" "${launcher[@]}" "$@" \
    >/dev/null
  cmake --build "$BFAR_SAN_BUILD" --parallel "$(nproc)"
}

# What the sanitizer runtimes do in the lane: any report ends the process
# with a failure (the code is built with -fno-sanitize-recover=all); leaks
# are checked, OpenMPI's own (and only those) suppressed by tests/lsan.supp.
# intercept_tls_get_addr=0: LSan then does not scan the dynamic TLS blocks
# of dlopen'd modules (static TLS and every thread's stack still are). In an
# OpenCL test (PoCL loads its compiled kernels as dlopen'd modules) clang
# 14's LSan recorded a bogus block (verbosity=1: "DTLS 5 at
# 0x000000000aae-0x000800001bb0") and its tracer died on it at exit ("Tracer
# caught signal 11"), failing the test after it had passed; one test more in
# detector_tests made it happen or not.
bfar_sanitizer_env() {
  export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:intercept_tls_get_addr=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$BFAR_ROOT/tests/lsan.supp:print_suppressions=0
}

# For the MPI tests only: OpenMPI's allocations are attributed to its
# libraries (so tests/lsan.supp matches them) only with the slow unwinder
# (its libraries have no frame pointers; too slow for the whole suite) and
# with its plugins kept loaded at MPI_Finalize (a dlclose'd plugin's frames
# read "<unknown module>"). Checked: a sanitized MPI_Init/MPI_Finalize
# program under `mpirun -np 2` reports leaks in libmpi.so without the file
# and none with it.
bfar_sanitizer_mpi_env() {
  export ASAN_OPTIONS=$ASAN_OPTIONS:fast_unwind_on_malloc=0
  export OMPI_MCA_mca_base_component_disable_dlclose=1
}

# The lane's ctest: the whole C++ suite and a short run of every fuzz target,
# minus what cannot run sanitized: the consumer_* tests configure and build
# separate projects against the installed static libraries with plain flags,
# which cannot link objects compiled with ASan (they test packaging, which
# the Release lane covers).
BFAR_SAN_EXCLUDE='^consumer_'

bfar_sanitizer_lane() {
  local built=$SECONDS
  bfar_sanitizer_build
  echo "Sanitizer lane: built in $((SECONDS - built)) s"
  bfar_sanitizer_env
  (
    cd "$BFAR_SAN_BUILD"
    export BFAR_REQUIRE_OPENCL=1
    local status=0
    ctest --output-on-failure --parallel "$(nproc)" -E "$BFAR_SAN_EXCLUDE|^GridMpi\." \
      --output-junit "$BFAR_SAN_BUILD/ctest-junit.xml" "$@" || status=$?
    bfar_sanitizer_mpi_env
    ctest --output-on-failure -R '^GridMpi\.' --output-junit "$BFAR_SAN_BUILD/ctest-junit-mpi.xml" \
      "$@" || status=$?
    exit $status
  )
}
