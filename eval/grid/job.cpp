#include "bfar/eval/grid/job.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bfar/eval/grid/fingerprint.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/features.hpp"
#include "bfar/odometry/odometry.hpp"

namespace bfar::eval {
namespace {

std::optional<double> finite_or_empty(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? v : std::nullopt;
}

// Decoded bytes of one scan of `seq` (the preset's shape; the first scan's
// when the preset does not fix the bin count).
std::size_t scan_bytes(const io::Sequence& seq) {
  const auto& p = seq.preset();
  if (p.bins > 0 && p.azimuths > 0) return p.azimuths * p.bins;
  const io::SequenceScan first = seq.read(0);
  return first.scan.azimuths * first.scan.bins;
}

}  // namespace

Grid::Grid(GridSetup setup) : setup_(std::move(setup)) {
  points_ = grid_points(setup_.spec);  // validates the spec
  validate(setup_.evaluation);
  if (setup_.sequences.empty())
    throw ConfigError("sequences", "0", "the grid needs at least one training sequence");
  if (setup_.frames && *setup_.frames == 0)
    throw ConfigError("frames", "0", "must be at least 1");
  // Any cell's detector stands for all in the fingerprint (scale and offset
  // are not part of it).
  const DetectorConfig detector = detector_at(setup_.spec, points_.front());
  for (const GridSequence& gs : setup_.sequences) {
    if (gs.sequence == nullptr) throw ConfigError("sequences", "null", "a sequence is missing");
    const io::Sequence& seq = *gs.sequence;
    std::string name = seq.root().filename().string();
    if (name.find_first_of(",\r\n") != std::string::npos)
      throw ConfigError("sequence", name,
                        "a folder name with ',' or a line break cannot be a CSV key; rename it");
    if (std::find(names_.begin(), names_.end(), name) != names_.end())
      throw ConfigError("sequence", name,
                        "two training sequences have this folder name (the grid's key)");
    odometry::OdometryConfig config = gs.odometry;
    config.features.detector = detector;
    odometry::validate(config);
    const std::size_t end = setup_.frames ? std::min(*setup_.frames, seq.size()) : seq.size();
    if (end == 0) throw ConfigError("sequence", name, "has no scans");
    fingerprint_texts_.push_back(
        eval::fingerprint_text(gs.odometry, detector, setup_.evaluation, seq, end));
    fingerprints_.push_back(fingerprint_of(fingerprint_texts_.back()));
    names_.push_back(std::move(name));
    ends_.push_back(end);
  }
  // Cache the sequences' decoded scans, in setup order, while they fit.
  std::size_t budget = setup_.scan_cache_bytes;
  for (std::size_t s = 0; s < setup_.sequences.size(); ++s) {
    const io::Sequence& seq = *setup_.sequences[s].sequence;
    if (const auto& given = setup_.sequences[s].scans) {
      if (given->size() != ends_[s])
        throw ConfigError("scans", std::to_string(given->size()),
                          "the decoded scans of " + names_[s] + " must be the " +
                              std::to_string(ends_[s]) + " scans the grid runs");
      scans_.push_back(given);
      continue;
    }
    const std::size_t bytes = budget == 0 ? 0 : scan_bytes(seq) * ends_[s];
    if (budget > 0 && bytes <= budget) {
      scans_.push_back(std::make_shared<GridScans>(seq, ends_[s]));
      budget -= bytes;
    } else {
      scans_.push_back(nullptr);
    }
  }
}

GridJob Grid::job(std::size_t index) const {
  if (index >= jobs())
    throw InputError("grid job " + std::to_string(index) + " does not exist (" +
                     std::to_string(jobs()) + " jobs)");
  return {index, index / sequences(), index % sequences()};
}

GridRow Grid::key_row(std::size_t index) const {
  const GridJob j = job(index);
  const GridPoint& p = points_[j.point];
  GridRow row;
  row.a = p.a;
  row.b = p.b;
  row.pfa_ub = p.pfa_ub;
  row.sequence = names_[j.sequence];
  row.fingerprint = fingerprints_[j.sequence];
  return row;
}

RunOptions Grid::run_options(std::size_t index) const {
  const GridJob j = job(index);
  RunOptions options;
  options.odometry = setup_.sequences[j.sequence].odometry;
  options.odometry.features.detector = detector_at(setup_.spec, points_[j.point]);
  options.threads = 1;  // jobs run in parallel, not the stages of one job
  options.end = ends_[j.sequence];
  options.evaluation = setup_.evaluation;
  return options;
}

GridRow Grid::run(std::size_t index, const std::function<void()>& on_scan) const {
  RunOptions options = run_options(index);
  const std::size_t s = job(index).sequence;
  const io::Sequence& sequence = *setup_.sequences[s].sequence;
  if (scans_[s]) {
    validate(options, sequence);
    return row_of(key_row(index), run_on_scans(sequence, scans_[s]->scans(), options, on_scan));
  }
  if (on_scan) options.progress = [&on_scan](std::size_t, std::size_t) { on_scan(); };
  return row_of(key_row(index), run_sequence(sequence, options));
}

GridRow row_of(GridRow row, const RunResult& result) {
  if (result.evaluation) {
    const auto& e = *result.evaluation;
    row.trans_err_pct = finite_or_empty(e.drift.overall.trans_err_pct);
    row.rot_err_deg_per_100m = finite_or_empty(e.drift.overall.rot_err_deg_per_100m);
    row.ate_m = finite_or_empty(e.ate.rmse_m);
    row.ate_unaligned_m = finite_or_empty(e.ate_unaligned.rmse_m);
  }
  row.frames = result.frames;
  row.degenerate = result.degenerate;
  row.detections_per_scan = std::isfinite(result.mean_detections) ? result.mean_detections : 0.0;
  row.hz = std::isfinite(result.hz) ? result.hz : 0.0;
  row.wall_s = std::isfinite(result.wall_s) ? result.wall_s : 0.0;
  return row;
}

}  // namespace bfar::eval
