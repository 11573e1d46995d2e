// Helpers shared by the simulator tests: small hand-made scenes, scan
// statistics and a scratch directory per test.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "../io/io_test_support.hpp"
#include "bfar/core/scan.hpp"
#include "bfar/sim/simulator.hpp"

namespace bfar::sim::test {

namespace fs = std::filesystem;

/// An empty world (no ground return) with the given scatterers.
inline World empty_world(const std::vector<Scatterer>& points = {}) {
  World w;
  w.scatterers = points;
  w.ground.level_db = -100.0f;
  return w;
}

/// A straight drive along +x from the origin at `speed` m/s.
inline Trajectory straight_drive(double speed, double length = 500.0) {
  Route route(io::Pose2{0.0, 0.0, 0.0});
  route.add_line(length);
  return Trajectory(std::move(route), speed);
}

/// A radar without the random per-scan effects that a geometry test must not see.
inline RadarConfig quiet_radar() {
  RadarConfig r;
  r.interference_probability = 0.0;
  return r;
}

inline Scatterer pole(double x, double y, float rcs_db = 20.0f) {
  Scatterer p;
  p.x = x, p.y = y;
  p.rcs_db = rcs_db;
  p.key = 1;
  return p;
}

/// Cell (azimuth, bin) of a const scan.
inline int at(const ScanU8& s, std::size_t azimuth, std::size_t bin) { return s.row(azimuth)[bin]; }

struct Stats {
  double mean = 0, sd = 0, zeros = 0, saturated = 0;
  int p99 = 0, max = 0;
};

/// Statistics of the range bins of several scans pooled.
inline Stats stats_of(const std::vector<ScanU8>& scans) {
  std::vector<double> hist(256, 0.0);
  double n = 0, sum = 0, sum2 = 0;
  for (const ScanU8& s : scans)
    for (const std::uint8_t v : s.data) {
      hist[v] += 1;
      sum += v;
      sum2 += static_cast<double>(v) * v;
      n += 1;
    }
  Stats st;
  st.mean = sum / n;
  st.sd = std::sqrt(std::max(0.0, sum2 / n - st.mean * st.mean));
  st.zeros = hist[0] / n;
  st.saturated = hist[255] / n;
  double acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += hist[static_cast<std::size_t>(v)];
    if (acc < 0.99 * n) st.p99 = v + 1;
    if (hist[static_cast<std::size_t>(v)] > 0) st.max = v;
  }
  return st;
}

/// A fresh directory per test (the io tests' fixture).
using ScratchDir = io::test::ScratchDirTest;

/// Names in a directory (sorted).
inline std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace bfar::sim::test
