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
  if(ARG_INTERNAL)
    return()
  endif()
  install(TARGETS ${target} EXPORT bfarTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(header ${ARG_PUBLIC_HEADERS})
    get_filename_component(subfolder ${header} DIRECTORY)
    install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bfar/${folder}/${subfolder})
  endforeach()
endfunction()
