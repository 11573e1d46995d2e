find_package(PNG REQUIRED)
bfar_library(io SOURCES
  atomic_file.cpp
  npy.cpp
  oxford_png.cpp
  scan_file.cpp
  DEPS bfar::kernels
  PRIVATE_DEPS PNG::PNG)
