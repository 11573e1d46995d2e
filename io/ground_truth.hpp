// Ground truth of a dataset sequence, matched to its scans and expressed in
// the one convention of pose2.hpp (T_{A<-B}; relative motion of scan i is
// T_{i-1<-i}, x > 0 driving forward), in the frame the preset's angles use
// (dataset_preset.hpp), so odometry from (r cos θ, r sin θ) points is
// directly comparable.
//
// Sources:
//   * Oxford gt/radar_odometry.csv (relative). Header row naming at least x,
//     y, yaw, source_radar_timestamp, destination_radar_timestamp (any column
//     order). A row is T_{destination<-source}: the pose of the source scan in
//     the destination scan's frame (in the real files the source is the later
//     scan of a consecutive pair). Rows are matched to scans by those two
//     radar stamps, never by row order: a row whose stamps are consecutive
//     scans i-1, i gives relative[i] (a row written the other way round,
//     source = i-1, is inverted); rows naming a stamp that is no scan, or two
//     scans that are not consecutive, are counted as unmatched. The first row
//     for a pair wins; later ones are reported.
//   * Boreas applanix/radar_poses.csv (absolute, ENU). Header
//     GPSTime,easting,northing,altitude,...,roll,pitch,heading,... (columns
//     found by name; a file without header is read positionally). GPSTime is
//     the radar stamp in µs (the scan's file name) and must match exactly.
//     The pose is T_{enu<-radar} with pyboreas' rotation convention
//     (rigid3.hpp from_boreas_pose); no extrinsic is applied because the file
//     already describes the radar frame.
//   * MulRan global_pose.csv (absolute): no header, "<ns>,r11,r12,r13,tx,r21,
//     r22,r23,ty,r31,r32,r33,tz" per row (T_{world<-base}, row-major 3x4), at
//     its own rate. A scan at stamp t is matched when rows lie at t0 <= t <= t1
//     with t - t0 and t1 - t both within `tolerance_us`; the pose is
//     interpolated geodesically in SE(3) (rigid3.hpp). The extrinsic
//     `sensor_in_vehicle` (MulRan's base -> radar calibration) is applied,
//     T_{world<-radar} = T_{world<-base} * T_{base<-radar}, so relative poses
//     are the radar's own motion like Oxford's and Boreas'; pass identity to
//     keep the base frame.
// Absolute sources give relative[i] = proj(T_{w<-i-1}^-1 T_{w<-i}) and
// absolute[i] = proj(T_{w<-ref}^-1 T_{w<-i}), ref = the first scan with a pose
// (normally scan 0): the full 3-D relative transform is computed first and
// projected to SE(2) last (x, y of the translation, yaw = atan2(R10, R00)).
// The Oxford source gives absolute[0] = identity and absolute[i] =
// absolute[i-1] * relative[i] while the chain is unbroken; after a pair
// without ground truth, absolute poses are absent (nullopt) rather than
// guessed.
//
// Errors: bfar::IoError(path, problem) for an unreadable file, a missing
// header column, or a row that is not numbers or has the wrong number of
// fields (with its line number). Matching problems (rows matching no scan,
// scans without ground truth, non-monotonic pose stamps, nothing matched) are
// returned as problem strings, not thrown. Thread-safe; one pass over the
// file, O(rows log scans).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/io/pose2.hpp"

namespace bfar::io {

struct GroundTruth {
  std::vector<std::optional<Pose2>> relative;  ///< per scan: T_{i-1<-i}; [0] is nullopt
  std::vector<std::optional<Pose2>> absolute;  ///< per scan: T_{ref<-i}
  std::size_t pairs_matched = 0;    ///< consecutive scan pairs with a relative pose
  std::size_t rows = 0;             ///< data rows read
  std::size_t rows_unmatched = 0;   ///< rows that matched no scan (pair)
  std::vector<std::string> problems;
};

/// Oxford radar_odometry.csv; `stamps_us` strictly increasing.
GroundTruth read_oxford_odometry(const std::filesystem::path& csv,
                                 std::span<const std::int64_t> stamps_us);

/// Boreas applanix/radar_poses.csv; `stamps_us` strictly increasing.
GroundTruth read_boreas_poses(const std::filesystem::path& csv,
                              std::span<const std::int64_t> stamps_us);

/// MulRan global_pose.csv; `stamps_us` strictly increasing.
GroundTruth read_mulran_poses(const std::filesystem::path& csv,
                              std::span<const std::int64_t> stamps_us,
                              const Pose2& sensor_in_vehicle, std::int64_t tolerance_us);

/// The readers above on a file's content (what they do after reading it; the
/// fuzz targets call them); `csv` names the file in errors and problems.
GroundTruth parse_oxford_odometry(std::string_view text, const std::filesystem::path& csv,
                                  std::span<const std::int64_t> stamps_us);
GroundTruth parse_boreas_poses(std::string_view text, const std::filesystem::path& csv,
                               std::span<const std::int64_t> stamps_us);
GroundTruth parse_mulran_poses(std::string_view text, const std::filesystem::path& csv,
                               std::span<const std::int64_t> stamps_us,
                               const Pose2& sensor_in_vehicle, std::int64_t tolerance_us);

}  // namespace bfar::io
