// Where a dataset sequence keeps its scans, index and ground truth, and the
// list of its scans — found from the folder alone, without decoding a scan.
//
// Layouts recognised (PATH may be the sequence root or its scan folder):
//   oxford   <root>/radar/<µs>.png, <root>/radar.timestamps ("<µs> <flag>"
//            lines), <root>/gt/radar_odometry.csv, optional <root>/gps/
//   boreas   <root>/radar/<µs>.png with <root>/applanix/ or a root named
//            boreas-YYYY-MM-DD-HH-MM; <root>/applanix/radar_poses.csv
//   mulran   <root>/sensor_data/radar/polar/<ns>.png, optional
//            <root>/sensor_data/navtech_top_stamp.csv (one ns stamp a line),
//            <root>/global_pose.csv
//   radiate  <root>/Navtech_Polar/<n>.png (n = 000001, ...),
//            <root>/Navtech_Polar.txt ("Frame: N Time: <s.fraction>" lines)
// A root holding radar/ but neither applanix/ nor a boreas-* name is Oxford
// (the simulator writes that layout).
//
// Listing rules. The scans of a sequence are always in strictly increasing
// stamp order (duplicates dropped), whatever order an index file lists them
// in; every disagreement between the index file and the folder is returned as
// a problem string, never silently fixed:
//   * Oxford: the scans are the stamps of radar.timestamps that have a PNG;
//     PNGs it does not list are reported and not used. A missing
//     radar.timestamps is a problem, not an error: the scans are then all
//     radar/<µs>.png (a simulator folder or a partial download stays usable).
//   * MulRan: navtech_top_stamp.csv, when present, is checked the same way.
//   * RADIATE: Navtech_Polar.txt is required (the file names are frame
//     numbers, not times); frames without a time, and times without a file,
//     are reported and not used.
//   * Boreas: the file names are the stamps; there is no index file.
// Files whose name is not digits + ".png" are ignored and counted in a problem.
//
// Errors: bfar::IoError(path, problem) for a folder that is no known layout
// (saying what was expected), a required index file that is missing, a
// malformed index line (with its line number), or an unreadable folder.
// Thread-safe; reads the folder listing and the index file only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bfar/io/dataset_preset.hpp"

namespace bfar::io {

struct DatasetLayout {
  DatasetFormat format = DatasetFormat::oxford;
  std::filesystem::path root;          ///< the sequence folder
  std::filesystem::path scan_dir;      ///< radar/, sensor_data/radar/polar/ or Navtech_Polar/
  std::filesystem::path index_file;    ///< the stamp index (may not exist; see above)
  std::filesystem::path ground_truth;  ///< the ground-truth file's path (may not exist)
  bool has_gps = false;                ///< Oxford: <root>/gps/ exists
};

/// Finds the layout of `path` (the root or its scan folder). With `format`
/// the folder must have that format's scan folder; without, it is detected.
DatasetLayout detect_layout(const std::filesystem::path& path,
                            std::optional<DatasetFormat> format = std::nullopt);

struct ScanEntry {
  std::int64_t stamp_us = 0;     ///< scan stamp in µs (file name or index file)
  std::filesystem::path path;    ///< the scan file
};

struct ScanListing {
  std::vector<ScanEntry> scans;       ///< strictly increasing stamp_us
  std::vector<std::string> problems;  ///< index/folder disagreements (see above)
};

/// One line of a scan index file.
struct ScanIndexEntry {
  std::int64_t key = 0;       ///< the scan file's number (Oxford, MulRan: its stamp; RADIATE: frame)
  std::int64_t stamp_us = 0;  ///< the scan stamp it gives
  std::size_t line = 0;       ///< 1-based line in the index file
};

/// The entries of a radar.timestamps file's content ("<stamp> [<flag>]" per
/// line; MulRan's may be CSV), in file order. `format` (oxford or mulran)
/// picks the wording of errors, `unit` the stamps' unit. Throws IoError
/// naming `file` with the line of the first malformed line. What list_scans
/// does after reading the file; the fuzz targets call it.
std::vector<ScanIndexEntry> parse_stamp_index(std::string_view text,
                                              const std::filesystem::path& file,
                                              DatasetFormat format, StampUnit unit);

/// The entries of a RADIATE Navtech_Polar.txt file's content ("Frame: <n>
/// Time: <seconds>" per line). Throws IoError as above.
std::vector<ScanIndexEntry> parse_radiate_index(std::string_view text,
                                                const std::filesystem::path& file);

/// Lists the scans of `layout` (preset stamp unit: `unit`).
ScanListing list_scans(const DatasetLayout& layout, StampUnit unit);

/// Parses a decimal number of seconds ("1574859771.744660") into µs exactly
/// (digits past the sixth decimal are truncated). nullopt if `text` is not a
/// non-negative decimal number or overflows.
std::optional<std::int64_t> parse_seconds_to_us(std::string_view text) noexcept;

/// Unix time (s) of a Boreas folder name "boreas-YYYY-MM-DD-HH-MM" (UTC), or
/// nullopt for any other name.
std::optional<std::int64_t> boreas_folder_time(std::string_view folder_name) noexcept;

}  // namespace bfar::io
