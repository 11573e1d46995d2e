// Trajectory files: KITTI, TUM and Boreas, read into and written from
// bfar::eval::Trajectory (absolute SE(2) poses T_{world<-i}).
//
// Formats (one pose per line; numbers separated by spaces, tabs or commas;
// blank lines and lines starting with '#' are skipped in every format):
//   kitti   12 numbers: T_{world<-radar_i} as a row-major 3x4 [R | t]. No
//           timestamps: KITTI trajectories are matched frame by frame.
//   tum     8 numbers: "t x y z qx qy qz qw", t in seconds (read exactly to
//           the microsecond: the decimal text is parsed, not a double),
//           (qx qy qz qw) the rotation of T_{world<-i}, any non-zero norm.
//   boreas  13 numbers: an integer timestamp in microseconds, then
//           T_{radar_i<-world} (the *inverse* of KITTI's) as a row-major 3x4.
// 3-D poses are projected to SE(2) (se2_conversions.hpp): yaw from the
// rotation, z, roll and pitch ignored. A Boreas pose is inverted in 3-D
// before the projection. Rotations must be orthonormal within
// kRotationTolerance and proper (det > 0).
//
// Errors: readers throw bfar::IoError(path, problem) with the 1-based line,
// e.g. "line 17: expected 12 numbers, got 11", "line 3: value 5 is not
// finite (nan)", "line 8: timestamp 1000 us is not after the previous one",
// "no poses"; a missing file is "file does not exist". Writers throw
// InputError for a trajectory they cannot represent (non-finite values, no
// timestamps for tum/boreas) before touching the disk, and IoError naming
// the target for a failed write; the target is replaced atomically
// (io/atomic_file.hpp), so a failure leaves it as it was. Written numbers are
// the shortest text that reads back to the same double (exact round trip).
// All functions are thread-safe.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "bfar/eval/trajectory.hpp"

namespace bfar::eval {

enum class TrajectoryFormat { kitti, tum, boreas };

/// Largest accepted max |R^T R - I| of a rotation read from a file.
inline constexpr double kRotationTolerance = 1e-3;

/// "kitti" | "tum" | "boreas". Throws ConfigError(field, text, ...) otherwise.
TrajectoryFormat parse_trajectory_format(std::string_view text,
                                         std::string_view field = "format");
std::string_view format_name(TrajectoryFormat format) noexcept;

/// Whether files of this format carry timestamps (tum, boreas).
bool has_timestamps(TrajectoryFormat format) noexcept;

/// The format whose number count (12 kitti, 8 tum, 13 boreas) the first pose
/// line of `path` has. Throws IoError if the file cannot be read, has no pose
/// line, or the count matches no format.
TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path);

/// detect_trajectory_format on a file's content; errors name `name`.
TrajectoryFormat detect_trajectory_format_of(std::string_view text, std::string_view name);

/// Reads `path` in `format`; the result satisfies validate(). Throws IoError.
Trajectory read_trajectory(const std::filesystem::path& path, TrajectoryFormat format);

/// Parses file content (what read_trajectory does after reading the bytes);
/// `name` is the path the IoErrors name.
Trajectory parse_trajectory(std::string_view text, TrajectoryFormat format,
                            std::string_view name);

/// The file content for `trajectory` in `format` (one line per pose).
/// Throws InputError (see above).
std::string format_trajectory(const Trajectory& trajectory, TrajectoryFormat format);

/// Atomically writes format_trajectory(trajectory, format) to `path`.
void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      TrajectoryFormat format);

}  // namespace bfar::eval
