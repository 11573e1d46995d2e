# ctest driver: builds tests/consumer against bfar and runs it.
#   -DMODE=find_package   installs BFAR_BINARY_DIR into WORK/prefix first
#   -DMODE=add_subdirectory  builds bfar's sources inside the consumer
# Other inputs: CONSUMER_DIR, BFAR_SOURCE_DIR, BFAR_BINARY_DIR, WORK,
# CXX_COMPILER, BUILD_TYPE.
function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${rc}): ${command}\n${out}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
set(configure ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK}/build
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(MODE STREQUAL "find_package")
  run_step(${CMAKE_COMMAND} --install ${BFAR_BINARY_DIR} --prefix ${WORK}/prefix)
  # Only the public headers are installed: none of the internal ones.
  foreach(internal core/reference_rows.hpp cpu/cpu_backends.hpp cpu/row_ops.hpp opencl/cl_api.hpp)
    if(EXISTS ${WORK}/prefix/include/bfar/${internal})
      message(FATAL_ERROR "internal header installed: ${internal}")
    endif()
  endforeach()
  run_step(${configure} -DCMAKE_PREFIX_PATH=${WORK}/prefix)
elseif(MODE STREQUAL "add_subdirectory")
  run_step(${configure} -DBFAR_SOURCE_DIR=${BFAR_SOURCE_DIR})
else()
  message(FATAL_ERROR "MODE must be find_package or add_subdirectory, not '${MODE}'")
endif()
run_step(${CMAKE_COMMAND} --build ${WORK}/build --target consumer --parallel 2)
run_step(${WORK}/build/consumer)
message(STATUS "${step_output}")
