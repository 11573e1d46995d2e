// Hand-built dataset folders for the sequence-reader tests: each writes a
// small sequence in the real layout of its dataset (file names, index files,
// ground-truth CSV columns), with known stamps, pixel values and motions.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_gray.hpp"
#include "bfar/io/pose2.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::io::test {

namespace fs = std::filesystem;

/// The pixel every fixture writes at (azimuth, bin) of scan `seed`.
inline std::uint8_t pixel(std::size_t azimuth, std::size_t bin, std::size_t seed) {
  return static_cast<std::uint8_t>((azimuth * 7 + bin * 13 + seed * 29) % 251);
}

/// scan(azimuth, bin) of a const scan.
inline std::uint8_t cell(const ScanU8& scan, std::size_t azimuth, std::size_t bin) {
  return scan.row(azimuth)[bin];
}

inline void write_text(const fs::path& path, std::string_view text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  ASSERT_TRUE(out.good()) << path;
}

inline std::vector<std::int64_t> stamps_every(std::int64_t first, std::int64_t step, std::size_t n) {
  std::vector<std::int64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = first + static_cast<std::int64_t>(i) * step;
  return out;
}

/// A Navtech-row scan: stamps stamp0 + 625·a µs, evenly spaced encoder angles.
inline ScanU8 navtech_scan(std::size_t azimuths, std::size_t bins, std::int64_t stamp0,
                           std::size_t seed) {
  ScanU8 scan = ScanU8::zeros(azimuths, bins);
  for (std::size_t a = 0; a < azimuths; ++a) {
    scan.timestamps_us[a] = stamp0 + static_cast<std::int64_t>(a) * 625;
    for (std::size_t b = 0; b < bins; ++b) scan.at(a, b) = pixel(a, b, seed);
  }
  return scan;
}

inline void write_navtech_png(const fs::path& path, std::size_t azimuths, std::size_t bins,
                              std::int64_t stamp0, std::size_t seed) {
  fs::create_directories(path.parent_path());
  write_oxford_png(path, navtech_scan(azimuths, bins, stamp0, seed));
}

/// A transposed (MulRan / RADIATE) image: `bins` rows x `azimuths` columns.
inline void write_range_rows_png(const fs::path& path, std::size_t azimuths, std::size_t bins,
                                 std::size_t seed) {
  fs::create_directories(path.parent_path());
  GrayImage image{azimuths, bins, std::vector<std::uint8_t>(azimuths * bins)};
  for (std::size_t b = 0; b < bins; ++b)
    for (std::size_t a = 0; a < azimuths; ++a) image.pixels[b * azimuths + a] = pixel(a, b, seed);
  write_gray_png(path, image);
}

inline std::string number(double value) {
  std::ostringstream s;
  s << std::setprecision(17) << value;
  return s.str();
}

// --- Oxford ---------------------------------------------------------------------

inline constexpr const char* kOxfordGtHeader =
    "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
    "destination_radar_timestamp\n";

/// One radar_odometry.csv row: the pose of `source` in `destination`'s frame.
inline std::string oxford_gt_row(std::int64_t source, std::int64_t destination, const Pose2& motion) {
  return std::to_string(source + 3) + "," + std::to_string(destination + 3) + "," + number(motion.x) +
         "," + number(motion.y) + ",0.01,0.001,-0.002," + number(motion.yaw) + "," +
         std::to_string(source) + "," + std::to_string(destination) + "\n";
}

/// The motion T_{i-1<-i} the Oxford fixtures use: about 2 m forward, turning.
inline Pose2 oxford_motion(std::size_t i) {
  return {2.0 + 0.01 * static_cast<double>(i), 0.05 - 0.01 * static_cast<double>(i % 3),
          0.02 * static_cast<double>(i % 5) - 0.04};
}

/// <root>/radar/<stamp>.png, radar.timestamps (in order) and
/// gt/radar_odometry.csv with a row for every consecutive pair, written in
/// reverse order (rows must be matched by stamp, never by position).
inline std::vector<std::int64_t> write_oxford_folder(const fs::path& root, std::size_t n,
                                                     std::size_t azimuths = 6, std::size_t bins = 40) {
  const std::vector<std::int64_t> stamps = stamps_every(1547131046353776, 250000, n);
  std::string index, gt = kOxfordGtHeader;
  for (std::size_t i = 0; i < n; ++i) {
    write_navtech_png(root / "radar" / (std::to_string(stamps[i]) + ".png"), azimuths, bins,
                      stamps[i], i);
    index += std::to_string(stamps[i]) + " 1\n";
  }
  for (std::size_t i = n; i-- > 1;) gt += oxford_gt_row(stamps[i], stamps[i - 1], oxford_motion(i));
  write_text(root / "radar.timestamps", index);
  write_text(root / "gt" / "radar_odometry.csv", gt);
  return stamps;
}

// --- Boreas ---------------------------------------------------------------------

inline constexpr const char* kBoreasHeader =
    "GPSTime,easting,northing,altitude,vel_east,vel_north,vel_up,roll,pitch,heading,angvel_z,"
    "angvel_y,angvel_x\n";

/// The vehicle's planar ENU trajectory the Boreas fixtures use: 2 m per scan
/// along the heading, the heading growing by 0.05 rad per scan (a left turn).
struct EnuPose {
  double east, north, heading;
};
inline std::vector<EnuPose> boreas_trajectory(std::size_t n) {
  std::vector<EnuPose> out(n);
  out[0] = {623422.85, 4848820.47, 0.1};
  for (std::size_t i = 1; i < n; ++i)
    out[i] = {out[i - 1].east + 2.0 * std::cos(out[i - 1].heading),
              out[i - 1].north + 2.0 * std::sin(out[i - 1].heading), out[i - 1].heading + 0.05};
  return out;
}

/// A radar_poses.csv row for a radar mounted like Boreas' (roll = pi: z down).
inline std::string boreas_row(std::int64_t stamp, const EnuPose& p) {
  return std::to_string(stamp) + "," + number(p.east) + "," + number(p.north) +
         ",153.97,0.1,0.2,0.0," + number(std::numbers::pi) + ",0," + number(p.heading) +
         ",0.0,0.0,0.0\n";
}

/// <root>/radar/<stamp>.png and applanix/radar_poses.csv (root named by the caller).
inline std::vector<std::int64_t> write_boreas_folder(const fs::path& root, std::int64_t first_stamp,
                                                     std::size_t n, std::size_t bins = 40) {
  const std::vector<std::int64_t> stamps = stamps_every(first_stamp, 250000, n);
  const std::vector<EnuPose> trajectory = boreas_trajectory(n);
  std::string poses = kBoreasHeader;
  for (std::size_t i = 0; i < n; ++i) {
    write_navtech_png(root / "radar" / (std::to_string(stamps[i]) + ".png"), 6, bins, stamps[i], i);
    poses += boreas_row(stamps[i], trajectory[i]);
  }
  write_text(root / "applanix" / "radar_poses.csv", poses);
  return stamps;
}

// --- MulRan ---------------------------------------------------------------------

/// The base frame's planar pose at time t (s) in the MulRan fixtures: moving
/// at 8 m/s along a fixed direction while yawing at 0.3 rad/s (every
/// component linear in t, so geodesic interpolation reproduces it exactly).
inline Pose2 mulran_base_pose(double t) {
  return {100.0 + 8.0 * t * std::cos(0.4), -50.0 + 8.0 * t * std::sin(0.4), 0.2 + 0.3 * t};
}

inline std::string mulran_pose_row(std::int64_t stamp_ns, const Pose2& p) {
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  return std::to_string(stamp_ns) + "," + number(c) + "," + number(-s) + ",0," + number(p.x) + "," +
         number(s) + "," + number(c) + ",0," + number(p.y) + ",0,0,1,12.5\n";
}

/// <root>/sensor_data/radar/polar/<ns>.png (`bins` rows x 400 columns) and
/// global_pose.csv at 10 Hz covering [t0 - 0.3 s, t_last + 0.3 s].
inline std::vector<std::int64_t> write_mulran_folder(const fs::path& root, std::size_t n,
                                                     std::size_t bins = 30) {
  constexpr std::int64_t kT0 = 1566535000000000000;  // ns
  std::vector<std::int64_t> stamps_ns(n);
  for (std::size_t i = 0; i < n; ++i) {
    stamps_ns[i] = kT0 + static_cast<std::int64_t>(i) * 250000123;  // not on the gt grid
    write_range_rows_png(root / "sensor_data" / "radar" / "polar" / (std::to_string(stamps_ns[i]) + ".png"),
                         400, bins, i);
  }
  std::string gt;
  for (std::int64_t t = kT0 - 300000000; t <= stamps_ns.back() + 300000000; t += 100000000)
    gt += mulran_pose_row(t, mulran_base_pose(static_cast<double>(t - kT0) / 1e9));
  write_text(root / "global_pose.csv", gt);
  return stamps_ns;
}

// --- RADIATE --------------------------------------------------------------------

/// <root>/Navtech_Polar/<000001>.png (`bins` rows x 400 columns) and
/// Navtech_Polar.txt; returns the frame times in µs.
inline std::vector<std::int64_t> write_radiate_folder(const fs::path& root, std::size_t n,
                                                      std::size_t bins = 24) {
  std::vector<std::int64_t> stamps(n);
  std::string index;
  for (std::size_t i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06zu", i + 1);
    write_range_rows_png(root / "Navtech_Polar" / (std::string(name) + ".png"), 400, bins, i);
    stamps[i] = 1574859771744660 + static_cast<std::int64_t>(i) * 250013;
    char line[96];
    std::snprintf(line, sizeof line, "Frame: %s Time: %lld.%06lld\n", name,
                  static_cast<long long>(stamps[i] / 1000000), static_cast<long long>(stamps[i] % 1000000));
    index += line;
  }
  write_text(root / "Navtech_Polar.txt", index);
  return stamps;
}

}  // namespace bfar::io::test
