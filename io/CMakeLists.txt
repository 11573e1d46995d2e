find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
bfar_library(io SOURCES
  any_scan.cpp
  atomic_file.cpp
  dataset_layout.cpp
  dataset_preset.cpp
  dataset_scan.cpp
  ground_truth.cpp
  npy.cpp
  oxford_png.cpp
  png_decoder.cpp
  png_encode.cpp
  png_gray.cpp
  read_ahead.cpp
  rigid3.cpp
  scan_file.cpp
  sequence.cpp
  sequence_report.cpp
  PUBLIC_HEADERS
  any_scan.hpp
  atomic_file.hpp
  dataset_layout.hpp
  dataset_preset.hpp
  npy.hpp
  oxford_png.hpp
  png_encode.hpp
  pose2.hpp
  read_ahead.hpp
  scan_file.hpp
  sequence.hpp
  sequence_report.hpp
  DEPS bfar::core
  PRIVATE_DEPS PNG::PNG Threads::Threads)
