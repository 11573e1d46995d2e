# bfar::detector: the detector API (Detector, BatchDetector) and the backend
# registry. The backends (cpu/, opencl/) are object libraries folded into this
# one, so that linking bfar::detector is all a user does.
find_package(TBB REQUIRED)
bfar_library(detector SOURCES
  backend_registry.cpp
  batch_detector.cpp
  detector.cpp
  PUBLIC_HEADERS
  batch_detector.hpp
  detector.hpp
  registry.hpp
  DEPS bfar::core
  PRIVATE_DEPS TBB::tbb)
