// Two scans of the same ring of reflectors through the installed odometry
// headers (Eigen and Ceres found by bfar's package config): the second pose
// must stay near the first, since nothing moved.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "bfar/core/scan.hpp"
#include "bfar/odometry/odometry.hpp"

int run_odometry() {
  auto scan = bfar::Scan<std::uint8_t>::zeros(400, 1000);
  for (std::size_t a = 0; a < scan.azimuths; ++a)
    for (std::size_t b = 0; b < scan.bins; ++b)
      scan.data[a * scan.bins + b] = (b % 97 == 50 || (a % 50 == 7 && b > 300)) ? 200 : 10;
  bfar::odometry::Odometry odometry(bfar::odometry::preset("cfear3"));
  odometry.process(scan.view(), 0);
  const auto step = odometry.process(scan.view(), 250000);
  std::printf("pose %.3f %.3f\n", step.pose.x, step.pose.y);
  return std::hypot(step.pose.x, step.pose.y) < 1.0 ? 0 : 1;
}
