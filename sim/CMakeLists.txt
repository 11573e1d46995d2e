# bfar::sim: the synthetic spinning-radar simulator (docs/architecture.md, *The simulator's radar
# model*).
find_package(TBB REQUIRED)
bfar_library(sim SOURCES
  radar_model.cpp
  route.cpp
  scan_deposit.cpp
  scan_renderer.cpp
  scan_sampling.cpp
  scenario.cpp
  scene.cpp
  scene_highway.cpp
  scene_open.cpp
  scene_tunnel.cpp
  scene_urban.cpp
  sequence_writer.cpp
  simulator.cpp
  trajectory.cpp
  world.cpp
  world_parts.cpp
  PUBLIC_HEADERS
  radar_model.hpp
  random.hpp
  route.hpp
  scan_renderer.hpp
  scenario.hpp
  scene.hpp
  sequence_writer.hpp
  simulator.hpp
  trajectory.hpp
  world.hpp
  DEPS bfar::core bfar::io
  PRIVATE_DEPS TBB::tbb)
