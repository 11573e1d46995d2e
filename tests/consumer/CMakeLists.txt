# A project that uses bfar as a newcomer would: no C++ standard of its own (the
# targets carry C++20), either an installed bfar (find_package) or its source
# tree (add_subdirectory, BFAR_SOURCE_DIR set).
cmake_minimum_required(VERSION 3.22)
project(bfar_consumer LANGUAGES CXX)
if(BFAR_SOURCE_DIR)
  add_subdirectory(${BFAR_SOURCE_DIR} bfar)
  add_executable(consumer detect_main.cpp)
  target_link_libraries(consumer PRIVATE bfar::detector)
else()
  find_package(bfar REQUIRED)
  add_executable(consumer detect_main.cpp odometry_main.cpp)
  target_compile_definitions(consumer PRIVATE CONSUMER_WITH_ODOMETRY=1)
  target_link_libraries(consumer PRIVATE bfar::detector bfar::odometry bfar::io)
endif()
