#include "bfar/io/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

#include "bfar/io/dataset_scan.hpp"
#include "bfar/io/ground_truth.hpp"
#include "bfar/io/oxford_png.hpp"
#include "bfar/io/png_gray.hpp"
#include "bfar/core/error.hpp"

namespace bfar::io {
namespace {

namespace fs = std::filesystem;

void check_options(const SequenceOptions& o) {
  if (o.resolution_m && (!(*o.resolution_m > 0.0) || !std::isfinite(*o.resolution_m)))
    throw ConfigError("resolution_m", number_text(*o.resolution_m), "must be positive and finite");
  if (o.range_offset_m && !std::isfinite(*o.range_offset_m))
    throw ConfigError("range_offset_m", number_text(*o.range_offset_m), "must be finite");
  if (o.gt_tolerance_us < 0)
    throw ConfigError("gt_tolerance_us", std::to_string(o.gt_tolerance_us), "must not be negative");
  if (!(o.gap_factor > 1.0) || !std::isfinite(o.gap_factor))
    throw ConfigError("gap_factor", number_text(o.gap_factor), "must be finite and greater than 1");
}

std::string seconds_text(std::int64_t us) {
  return number_text(std::round(static_cast<double>(us) / 1e3) / 1e3) + " s";
}

// Boreas: resolution by acquisition date, RAS6 (Boreas-RT) by bin count.
DatasetPreset boreas_preset_of(const DatasetLayout& layout, const std::vector<ScanEntry>& scans,
                               std::vector<std::string>& problems) {
  const std::int64_t unix_time =
      boreas_folder_time(layout.root.filename().string()).value_or(scans.front().stamp_us / 1000000);
  std::size_t bins = 0;
  try {
    const PngSize size = read_png_size(scans.front().path);
    if (size.width > kOxfordMetadataColumns) bins = size.width - kOxfordMetadataColumns;
  } catch (const IoError& e) {
    problems.push_back(std::string("cannot read the first scan's header (") + e.what() +
                       "); the Boreas preset is chosen by date alone");
  }
  return boreas_preset_for(unix_time, bins);
}

}  // namespace

std::vector<std::string> find_gaps(std::span<const std::int64_t> stamps, double factor,
                                   std::size_t max_listed) {
  std::vector<std::string> out;
  if (stamps.size() < 3) return out;
  std::vector<std::int64_t> steps(stamps.size() - 1);
  for (std::size_t i = 1; i < stamps.size(); ++i) steps[i - 1] = stamps[i] - stamps[i - 1];
  std::vector<std::int64_t> sorted = steps;
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  const double median = static_cast<double>(*mid);
  std::size_t gaps = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (!(static_cast<double>(steps[i]) > factor * median)) continue;
    if (gaps++ < max_listed)
      out.push_back("gap: " + seconds_text(steps[i]) + " between scans " + std::to_string(i) +
                    " and " + std::to_string(i + 1) + " (stamps " + std::to_string(stamps[i]) +
                    " -> " + std::to_string(stamps[i + 1]) + " us; median step " +
                    seconds_text(*mid) + ")");
  }
  if (gaps > max_listed)
    out.push_back("... and " + std::to_string(gaps - max_listed) + " more gaps");
  return out;
}

Sequence Sequence::open(const fs::path& path, const SequenceOptions& options) {
  check_options(options);
  Sequence seq;
  seq.layout_ = detect_layout(path, options.format);
  const DatasetLayout& layout = seq.layout_;
  const StampUnit unit = default_preset(layout.format).stamp_unit;
  ScanListing listing = list_scans(layout, unit);
  seq.problems_ = std::move(listing.problems);
  if (listing.scans.empty()) {
    std::string why = "no scans (" + layout.scan_dir.filename().string() + "/<number>.png)";
    if (!seq.problems_.empty()) why += ": " + seq.problems_.front();
    throw IoError(layout.root.string(), why);
  }

  seq.preset_ = layout.format == DatasetFormat::boreas
                    ? boreas_preset_of(layout, listing.scans, seq.problems_)
                    : default_preset(layout.format);
  if (options.resolution_m) seq.preset_.resolution_m = *options.resolution_m;
  if (options.range_offset_m) seq.preset_.range_offset_m = *options.range_offset_m;
  if (!options.apply_extrinsics) seq.preset_.sensor_in_vehicle = Pose2::identity();

  seq.stamps_.reserve(listing.scans.size());
  seq.paths_.reserve(listing.scans.size());
  for (ScanEntry& e : listing.scans) {
    seq.stamps_.push_back(e.stamp_us);
    seq.paths_.push_back(std::move(e.path));
  }
  for (std::string& gap : find_gaps(seq.stamps_, options.gap_factor))
    seq.problems_.push_back(std::move(gap));

  const std::size_t n = seq.stamps_.size();
  seq.relative_.assign(n, std::nullopt);
  seq.absolute_.assign(n, std::nullopt);
  std::error_code ec;
  const bool gt_exists = !layout.ground_truth.empty() && fs::is_regular_file(layout.ground_truth, ec);
  if (options.load_ground_truth && gt_exists) {
    GroundTruth gt;
    switch (layout.format) {
      case DatasetFormat::oxford:
        gt = read_oxford_odometry(layout.ground_truth, seq.stamps_);
        break;
      case DatasetFormat::boreas:
        gt = read_boreas_poses(layout.ground_truth, seq.stamps_);
        break;
      case DatasetFormat::mulran:
        gt = read_mulran_poses(layout.ground_truth, seq.stamps_, seq.preset_.sensor_in_vehicle,
                               options.gt_tolerance_us);
        break;
      case DatasetFormat::radiate:
        break;
    }
    seq.has_gt_ = true;
    seq.relative_ = std::move(gt.relative);
    seq.absolute_ = std::move(gt.absolute);
    seq.gt_pairs_ = gt.pairs_matched;
    for (std::string& p : gt.problems) seq.problems_.push_back(std::move(p));
  } else if (options.load_ground_truth && !layout.ground_truth.empty()) {
    seq.problems_.push_back("no ground truth: " +
                            layout.ground_truth.lexically_relative(layout.root).string() +
                            " does not exist");
  }
  return seq;
}

void Sequence::check_index(std::size_t index, const char* what) const {
  if (index >= stamps_.size())
    throw InputError(std::string("Sequence::") + what + ": index " + std::to_string(index) +
                     " is out of range (" + std::to_string(stamps_.size()) + " scans)");
}

std::int64_t Sequence::stamp_us(std::size_t index) const {
  check_index(index, "stamp_us");
  return stamps_[index];
}

const fs::path& Sequence::path(std::size_t index) const {
  check_index(index, "path");
  return paths_[index];
}

double Sequence::duration_s() const noexcept {
  if (stamps_.size() < 2) return 0.0;
  return static_cast<double>(stamps_.back() - stamps_.front()) / 1e6;
}

SequenceScan Sequence::read(std::size_t index) const {
  check_index(index, "read");
  DatasetScan decoded = read_dataset_png(paths_[index], preset_, stamps_[index]);
  return {index, stamps_[index], paths_[index], std::move(decoded.scan), std::move(decoded.chirp)};
}

std::optional<std::size_t> Sequence::find(std::int64_t stamp) const noexcept {
  const auto it = std::lower_bound(stamps_.begin(), stamps_.end(), stamp);
  if (it == stamps_.end() || *it != stamp) return std::nullopt;
  return static_cast<std::size_t>(it - stamps_.begin());
}

std::size_t Sequence::nearest(std::int64_t stamp) const noexcept {
  const auto it = std::lower_bound(stamps_.begin(), stamps_.end(), stamp);
  if (it == stamps_.begin()) return 0;
  if (it == stamps_.end()) return stamps_.size() - 1;
  const auto before = it - 1;
  // Differences as unsigned: no overflow for any pair of int64 stamps here.
  const auto below = static_cast<std::uint64_t>(stamp) - static_cast<std::uint64_t>(*before);
  const auto above = static_cast<std::uint64_t>(*it) - static_cast<std::uint64_t>(stamp);
  return static_cast<std::size_t>((above < below ? it : before) - stamps_.begin());
}

const std::optional<Pose2>& Sequence::relative_pose(std::size_t index) const {
  check_index(index, "relative_pose");
  return relative_[index];
}

const std::optional<Pose2>& Sequence::absolute_pose(std::size_t index) const {
  check_index(index, "absolute_pose");
  return absolute_[index];
}

}  // namespace bfar::io
