// Detects one bright cell on a flat scan through the installed headers and
// prints "detections <n>"; with the odometry library, also runs a pipeline.
#include <cstdint>
#include <cstdio>
#include <vector>

#include "bfar/detector/detector.hpp"

#if CONSUMER_WITH_ODOMETRY
int run_odometry();
#endif

int main() {
  std::vector<std::uint8_t> cells(8 * 200, 20);
  cells[3 * 200 + 100] = 250;
  bfar::ScanViewU8 scan;
  scan.data = cells.data();
  scan.azimuths = 8;
  scan.bins = 200;
  scan.resolution_m = 0.5;
  bfar::DetectorConfig config;  // the defaults: BFAR, CA window
  bfar::Detector detector(config);
  bfar::Detections out;
  detector.detect(scan, out);
  std::printf("detections %zu\n", out.points.size());
#if CONSUMER_WITH_ODOMETRY
  return run_odometry();
#else
  return out.points.empty() ? 1 : 0;
#endif
}
