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

# bfar_library(<folder> SOURCES ... [DEPS ...]): the static library bfar_<folder>,
# exported as bfar::<folder>, with the folder's headers installed as
# include/bfar/<folder>/*.hpp.
function(bfar_library folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target bfar_${folder})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(bfar::${folder} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${folder} OUTPUT_NAME bfar_${folder})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${BFAR_INCLUDE_ROOT}>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  bfar_target_defaults(${target})
  install(TARGETS ${target} EXPORT bfarTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bfar/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()
