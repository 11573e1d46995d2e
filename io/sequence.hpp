// A dataset sequence (Oxford Radar RobotCar, Boreas, MulRan, RADIATE): its
// scans by index and by time, decoded lazily one at a time, and its ground
// truth in the convention of pose2.hpp.
//
//   auto seq = bfar::io::Sequence::open("/data/oxford/2019-01-10-11-46-21-radar-oxford-10k");
//   for (std::size_t i = 0; i < seq.size(); ++i) {
//     bfar::io::SequenceScan s = seq.read(i);          // decodes scan i only
//     if (const auto& motion = seq.relative_pose(i))   // T_{i-1<-i}, x > 0 forward
//       ...
//   }
// For a pass over a whole sequence use ReadAhead (read_ahead.hpp), which
// decodes the next scans on a background thread.
//
// Memory: a Sequence holds the scan list (stamp and path per scan), the
// ground truth (two optional poses per scan) and its problem list — never a
// decoded scan. Opening a 9000-scan Oxford sequence lists the folder, reads
// radar.timestamps and parses the ground-truth CSV in one pass; it decodes
// nothing (Boreas reads the 26-byte PNG header of its first scan to tell a
// RAS6 from a CIR204 scan).
//
// Conventions:
//   * Scans are in strictly increasing stamp order (dataset_layout.hpp).
//     stamp_us(i) is the scan's stamp in µs from its file name or index file
//     (MulRan ns and RADIATE s are converted); per-azimuth stamps are in the
//     decoded scan (dataset_scan.hpp).
//   * Angles: dataset_preset.hpp (the preset's sweep direction applied), so
//     points (r cos θ, r sin θ) are in the frame of the ground truth.
//   * relative_pose(i) = T_{i-1<-i} for i >= 1 when that pair has ground
//     truth; absolute_pose(i) = T_{ref<-i} (ground_truth.hpp: ref is scan 0
//     for Oxford; for Boreas and MulRan, the first scan that has a pose).
//
// Errors: open throws bfar::IoError naming the folder or file (no known
// layout, no scans, a required index file missing, malformed index or
// ground-truth lines) and ConfigError for invalid options; problems that do
// not prevent reading (gaps, non-monotonic or duplicate stamps, index/folder
// disagreements, unmatched ground truth) are collected in problems(). read
// throws IoError naming the scan file, InputError for an index out of range.
// Threads: a Sequence is immutable once open; every const member, read
// included, may be called from several threads at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bfar/io/dataset_layout.hpp"
#include "bfar/io/dataset_preset.hpp"
#include "bfar/io/pose2.hpp"
#include "bfar/core/scan.hpp"

namespace bfar::io {

struct SequenceOptions {
  std::optional<DatasetFormat> format = std::nullopt;  ///< nullopt: detected from the folder
  std::optional<double> resolution_m = std::nullopt;  ///< overrides the preset (e.g. 0.0432, the Oxford SDK's)
  std::optional<double> range_offset_m = std::nullopt;  ///< overrides the preset
  bool load_ground_truth = true;
  /// MulRan: move global_pose.csv's base-frame poses into the radar frame with
  /// the preset's sensor_in_vehicle (false keeps the base frame).
  bool apply_extrinsics = true;
  /// MulRan: a scan's pose is interpolated only between poses at most this far
  /// before and after it.
  std::int64_t gt_tolerance_us = 200000;
  /// A step between consecutive scans larger than this factor times the median
  /// step is reported as a gap.
  double gap_factor = 1.5;
};

/// One decoded scan of a sequence.
struct SequenceScan {
  std::size_t index = 0;
  std::int64_t stamp_us = 0;
  std::filesystem::path path;
  ScanU8 scan;
  std::vector<std::uint8_t> chirp;  ///< Boreas-RT: per-azimuth chirp byte; empty otherwise
};

class Sequence {
 public:
  /// Opens the sequence at `path` (its root or its scan folder).
  static Sequence open(const std::filesystem::path& path, const SequenceOptions& options = {});

  DatasetFormat format() const noexcept { return layout_.format; }
  /// The preset in use, with the options' overrides applied.
  const DatasetPreset& preset() const noexcept { return preset_; }
  const DatasetLayout& layout() const noexcept { return layout_; }
  const std::filesystem::path& root() const noexcept { return layout_.root; }

  std::size_t size() const noexcept { return stamps_.size(); }
  std::int64_t stamp_us(std::size_t index) const;
  std::span<const std::int64_t> stamps_us() const noexcept { return stamps_; }
  const std::filesystem::path& path(std::size_t index) const;
  /// Last stamp minus first, in seconds (0 for one scan).
  double duration_s() const noexcept;

  /// Decodes scan `index` (one file read; nothing is cached).
  SequenceScan read(std::size_t index) const;

  /// The scan whose stamp is exactly `stamp_us`, if any.
  std::optional<std::size_t> find(std::int64_t stamp_us) const noexcept;
  /// The scan whose stamp is closest to `stamp_us` (the earlier on a tie).
  std::size_t nearest(std::int64_t stamp_us) const noexcept;

  /// Whether a ground-truth file was found and read (it may match nothing).
  bool has_ground_truth() const noexcept { return has_gt_; }
  /// T_{i-1<-i}; nullopt for index 0 and for pairs without ground truth.
  const std::optional<Pose2>& relative_pose(std::size_t index) const;
  /// T_{ref<-i}; see the header comment.
  const std::optional<Pose2>& absolute_pose(std::size_t index) const;
  /// Consecutive scan pairs that have a relative pose.
  std::size_t gt_pairs_matched() const noexcept { return gt_pairs_; }

  /// What open found wrong without failing (human-readable, one per line).
  const std::vector<std::string>& problems() const noexcept { return problems_; }

 private:
  Sequence() = default;
  void check_index(std::size_t index, const char* what) const;

  DatasetLayout layout_;
  DatasetPreset preset_;
  std::vector<std::int64_t> stamps_;
  std::vector<std::filesystem::path> paths_;
  std::vector<std::optional<Pose2>> relative_, absolute_;
  std::size_t gt_pairs_ = 0;
  bool has_gt_ = false;
  std::vector<std::string> problems_;
};

/// Gaps in a strictly increasing stamp list: steps over `factor` times the
/// median step, as problem strings (at most `max_listed`, then a count).
std::vector<std::string> find_gaps(std::span<const std::int64_t> stamps_us, double factor,
                                   std::size_t max_listed = 5);

}  // namespace bfar::io
