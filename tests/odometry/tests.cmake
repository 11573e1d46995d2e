# bfar::odometry tests: unit tests of each stage, then the pipeline on
# synthetic scans rendered by tests/odometry/synthetic_radar.hpp.
bfar_test(odometry_tests OPTIMIZED
  SOURCES odometry/association_test.cpp odometry/config_test.cpp odometry/se2_test.cpp
          odometry/spatial_hash_test.cpp
          odometry/costs_test.cpp odometry/surface_points_test.cpp
          odometry/features_test.cpp odometry/motion_compensation_test.cpp
          odometry/keyframes_test.cpp odometry/odometry_test.cpp odometry/registration_test.cpp
          odometry/scan_faults_test.cpp odometry/square_root_rows_test.cpp
  DEPS bfar::odometry)
# Its own binary: it replaces the global operator new to count allocations.
bfar_test(odometry_allocation_tests SOURCES odometry/registration_alloc_test.cpp
  DEPS bfar::odometry)
