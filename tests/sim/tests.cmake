# bfar::sim tests: the simulator's contract, its scan statistics against real
# Oxford scans, and the Oxford folder writer.
bfar_test(sim_tests OPTIMIZED
  SOURCES sim/simulator_test.cpp sim/statistics_test.cpp sim/sequence_writer_test.cpp
          sim/fidelity_test.cpp sim/route_test.cpp
  DEPS bfar::sim bfar::io)
if(BFAR_BUILD_APPS)
  # `bfar simulate`, run against the built binary.
  find_package(nlohmann_json 3.10 REQUIRED)
  bfar_test(sim_cli_tests SOURCES sim/cli_simulate_test.cpp DEPS bfar::sim bfar::io nlohmann_json::nlohmann_json)
  target_compile_definitions(sim_cli_tests PRIVATE BFAR_EXE="$<TARGET_FILE:bfar>")
  add_dependencies(sim_cli_tests bfar)
endif()
# Simulated urban scans against the real Oxford clip of ../shared (skipped
# where absent): count statistics and detections per scan.
bfar_test(sim_real_fidelity_tests OPTIMIZED SOURCES sim/real_fidelity_test.cpp
          DEPS bfar::sim bfar::io bfar::eval bfar::odometry)
target_compile_definitions(sim_real_fidelity_tests PRIVATE BFAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
