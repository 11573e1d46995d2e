# bfar::sim tests: the simulator's contract, its scan statistics against real
# Oxford scans, and the Oxford folder writer.
bfar_test(sim_tests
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
