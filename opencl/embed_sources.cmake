# cmake -DOUTPUT=<file.cpp> -DSOURCES=<a.cl|b.cl> -P embed_sources.cmake
# Writes bfar::opencl::kProgramSource: the sources concatenated, with
# floating-point contraction forbidden for the whole program.
set(text "#pragma OPENCL FP_CONTRACT OFF\n")
string(REPLACE "|" ";" SOURCES "${SOURCES}")
foreach(source ${SOURCES})
  file(READ ${source} content)
  string(APPEND text "${content}\n")
endforeach()
if(text MATCHES "\\)BFARCL\"")
  message(FATAL_ERROR "OpenCL sources contain the raw-string delimiter )BFARCL\"")
endif()
file(WRITE ${OUTPUT}.tmp
  "// Generated from opencl/kernels/*.cl by embed_sources.cmake; do not edit.\n"
  "#include \"bfar/opencl/cl_runtime.hpp\"\n\n"
  "namespace bfar::opencl {\n"
  "const char* const kProgramSource = R\"BFARCL(${text})BFARCL\";\n"
  "}  // namespace bfar::opencl\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)
