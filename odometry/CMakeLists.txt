# bfar::odometry: the CFEAR-style radar odometry pipeline (docs/architecture.md, *Data flow*). Eigen
# and Ceres appear in public headers (surface points, cost functions), so both are public
# dependencies.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
bfar_library(odometry SOURCES
  association.cpp
  config.cpp
  cost_model.cpp
  costs.cpp
  features.cpp
  keyframes.cpp
  motion_compensation.cpp
  nearest_grid.cpp
  odometry.cpp
  registration.cpp
  scan_faults.cpp
  se2.cpp
  spatial_hash.cpp
  square_root_rows.cpp
  surface_points.cpp
  PUBLIC_HEADERS
  association.hpp
  config.hpp
  features.hpp
  keyframes.hpp
  nearest_grid.hpp
  odometry.hpp
  registration.hpp
  scan_faults.hpp
  se2.hpp
  spatial_hash.hpp
  surface_points.hpp
  DEPS bfar::detector bfar::io Eigen3::Eigen Ceres::ceres)
