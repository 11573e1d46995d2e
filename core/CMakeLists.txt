# bfar::core: what every other layer stands on: errors, scan views, the
# detector configuration and its exact threshold math, detections, the Kernel
# and Backend interfaces the backends implement, and the thread-count rule.
# number_text.hpp (one text token as a number, for every text reader),
# reference_rows.hpp (the scalar oracle's row arithmetic, shared by every
# backend), estimator_tables.hpp (the per-window-size estimators and uint8
# lookup tables every backend builds) and vector_loops.hpp (BFAR_VECTOR_LOOPS:
# the sanitizer lane's per-access UBSan checks off where long loops must
# vectorise) and fnv1a.hpp (the content keys of grid fingerprints and simulator
# output) are internal and not installed.
find_package(TBB REQUIRED)
bfar_library(core SOURCES
  detections.cpp
  detector_config.cpp
  domain.cpp
  estimator_tables.cpp
  scan.cpp
  threads.cpp
  threshold_math.cpp
  PUBLIC_HEADERS
  backend.hpp
  detections.hpp
  detector_config.hpp
  domain.hpp
  error.hpp
  scan.hpp
  threads.hpp
  threshold_math.hpp
  window.hpp
  PRIVATE_DEPS TBB::tbb)
