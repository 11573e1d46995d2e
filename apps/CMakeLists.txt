find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_executable(bfar
  main.cpp
  cmd_backends.cpp
  cmd_bench.cpp
  cmd_demo.cpp
  cmd_detect.cpp
  cmd_eval.cpp
  cmd_experiments.cpp
  cmd_grid.cpp
  cmd_info.cpp
  cmd_odometry.cpp
  cmd_pfa.cpp
  cmd_show.cpp
  cmd_simulate.cpp
  demo_scan.cpp
  detector_options.cpp
  experiments_analysis.cpp
  experiments_csv.cpp
  experiments_figures.cpp
  experiments_lists.cpp
  experiments_markdown.cpp
  experiments_plan.cpp
  experiments_report.cpp
  experiments_text.cpp
  interrupt.cpp
  odometry_outputs.cpp
  odometry_preset.cpp
  progress.cpp
  scan_picture.cpp
  sequence_options.cpp
  simulated_sequences.cpp)
target_link_libraries(bfar PRIVATE bfar::bench bfar::eval bfar::odometry bfar::sim bfar::io bfar::detector CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(bfar PRIVATE ${BFAR_INCLUDE_ROOT})
target_compile_definitions(bfar PRIVATE BFAR_VERSION="${PROJECT_VERSION}")
bfar_target_defaults(bfar)
install(TARGETS bfar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
bfar_unity_build(bfar)
target_compile_options(bfar PRIVATE ${BFAR_CLI_FLAGS})
