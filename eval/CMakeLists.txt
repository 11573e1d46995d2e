# bfar::eval (docs/architecture.md, *Layers* and *Evaluation*): trajectory files, KITTI drift, ATE,
# RPE, and the matplotlib plots. The plotting script is embedded at build time: embed_scripts.cmake
# turns scripts/plot.py into a C++ raw string, regenerated when the script changes.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)

# The python3 that has matplotlib, found once at configure time and tried
# first at run time (plot.hpp); BFAR_PYTHON overrides it when bfar runs.
set(BFAR_PLOT_PYTHON "" CACHE FILEPATH
    "Python interpreter with matplotlib for bfar's plots (empty: search at configure time)")
set(bfar_plot_python "${BFAR_PLOT_PYTHON}")
if(NOT bfar_plot_python)
  find_program(bfar_python3_on_path NAMES python3 NO_CACHE)
  foreach(candidate ${bfar_python3_on_path} /usr/bin/python3)
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import matplotlib"
                      RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET TIMEOUT 60)
      if(rc EQUAL 0)
        set(bfar_plot_python ${candidate})
        break()
      endif()
    endif()
  endforeach()
endif()
if(bfar_plot_python)
  message(STATUS "bfar: plots with ${bfar_plot_python}")
else()
  message(STATUS "bfar: no python3 with matplotlib found; plots will search at run time "
                 "(install python3-matplotlib)")
endif()

set(BFAR_PLOT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot.py)
set(BFAR_PLOT_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp)
add_custom_command(
  OUTPUT ${BFAR_PLOT_GENERATED}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${BFAR_PLOT_GENERATED} -DSCRIPT=${BFAR_PLOT_SCRIPT}
          -DSYMBOL=kPlotScript -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_scripts.cmake
  DEPENDS ${BFAR_PLOT_SCRIPT} ${CMAKE_CURRENT_SOURCE_DIR}/embed_scripts.cmake
  COMMENT "Embedding the plotting script"
  VERBATIM)

# MPI for `mpirun bfar grid` (grid/mpi.hpp): AUTO builds it when
# find_package(MPI) finds a C++ MPI (Debian: libopenmpi-dev openmpi-bin), ON
# requires it, OFF leaves it out (run_grid_mpi then throws). Only the C API
# is used, so the deprecated MPI C++ bindings are skipped.
set(BFAR_WITH_MPI AUTO CACHE STRING "Build MPI support for bfar grid: AUTO (when MPI is found), ON, OFF")
set_property(CACHE BFAR_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(BFAR_HAVE_MPI OFF)
if(NOT BFAR_WITH_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)
  if(BFAR_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(BFAR_HAVE_MPI ON)
  endif()
endif()
set(BFAR_HAVE_MPI ${BFAR_HAVE_MPI} PARENT_SCOPE)  # tests/eval registers the mpirun test
message(STATUS "bfar: MPI for bfar grid ${BFAR_HAVE_MPI}")

bfar_library(eval SOURCES
  association.cpp
  ate.cpp
  benchmark_detectors.cpp
  benchmark_protocol.cpp
  evaluation.cpp
  evaluation_json.cpp
  grid/fingerprint.cpp
  grid/job.cpp
  grid/mpi.cpp
  grid/row.cpp
  grid/runner.cpp
  grid/scans.cpp
  grid/spec.cpp
  grid/store.cpp
  grid/summary.cpp
  kitti_drift.cpp
  plot.cpp
  plot_process.cpp
  rpe.cpp
  run_batch.cpp
  se2_conversions.cpp
  sequence_run.cpp
  trajectory.cpp
  trajectory_io.cpp
  ${BFAR_PLOT_GENERATED}
  PUBLIC_HEADERS
  association.hpp
  ate.hpp
  benchmark_detectors.hpp
  benchmark_protocol.hpp
  evaluation.hpp
  evaluation_json.hpp
  grid/job.hpp
  grid/mpi.hpp
  grid/row.hpp
  grid/runner.hpp
  grid/scans.hpp
  grid/spec.hpp
  grid/store.hpp
  grid/summary.hpp
  kitti_drift.hpp
  plot.hpp
  rpe.hpp
  run_batch.hpp
  sequence_run.hpp
  trajectory.hpp
  trajectory_io.hpp
  DEPS bfar::io bfar::odometry nlohmann_json::nlohmann_json
  PRIVATE_DEPS TBB::tbb)
set_source_files_properties(plot_process.cpp PROPERTIES
  COMPILE_DEFINITIONS "BFAR_PLOT_PYTHON=\"${bfar_plot_python}\"")
if(BFAR_HAVE_MPI)
  target_link_libraries(bfar_eval PRIVATE MPI::MPI_CXX)
  set_source_files_properties(grid/mpi.cpp PROPERTIES COMPILE_DEFINITIONS "BFAR_HAVE_MPI=1")
else()
  set_source_files_properties(grid/mpi.cpp PROPERTIES COMPILE_DEFINITIONS "BFAR_HAVE_MPI=0")
endif()
