# The Python extension bfar._bfar (nanobind), linked statically against the
# same libraries as the CLI. Built by scikit-build-core for `pip install .`
# (pyproject.toml), or by a plain CMake build with -DBFAR_BUILD_PYTHON=ON
# (scripts/test), which then only needs nanobind importable by Python_EXECUTABLE.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
if(NOT nanobind_DIR)
  # nanobind ships its CMake package inside the Python package.
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
endif()
find_package(nanobind CONFIG REQUIRED)

# NB_STATIC: nanobind's own runtime linked in, one .so to install.
nanobind_add_module(bfar_python NB_STATIC
  src/module.cpp
  src/arrays.cpp
  src/errors.cpp
  src/scan.cpp
  src/detector.cpp
  src/threshold_math.cpp
  src/io.cpp
  src/odometry.cpp
  src/simulator.cpp
  src/evaluation.cpp)
set_target_properties(bfar_python PROPERTIES OUTPUT_NAME _bfar)
target_link_libraries(bfar_python PRIVATE bfar::detector bfar::io bfar::sim bfar::odometry
                                          bfar::eval)
# Not bfar_target_defaults: nanobind's headers are not -Wconversion/-Wshadow
# clean, and BFAR_WERROR must not fail on them.
target_compile_options(bfar_python PRIVATE -Wall -ffp-contract=off)

# The wheel holds bfar/_bfar*.so (this component, which scikit-build-core
# installs alone) and python/bfar/*. EXCLUDE_FROM_ALL: a plain `cmake
# --install` of the C++ library (find_package users, tests/consumer) stays
# without it.
install(TARGETS bfar_python LIBRARY DESTINATION bfar COMPONENT python EXCLUDE_FROM_ALL)
