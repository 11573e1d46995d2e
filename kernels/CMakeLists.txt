bfar_library(kernels SOURCES
  backend_registry.cpp
  detections.cpp
  detector.cpp
  detector_config.cpp
  domain.cpp
  scalar_backend.cpp
  scan.cpp
  threshold_math.cpp)
