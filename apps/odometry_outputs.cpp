#include "bfar/apps/odometry_outputs.hpp"

#include <system_error>

#include "bfar/eval/evaluation_json.hpp"
#include "bfar/eval/plot.hpp"
#include "bfar/eval/trajectory_io.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

eval::PlotSeries series_of(const eval::Trajectory& t, std::string name, std::string color,
                           bool dashed) {
  eval::PlotSeries s;
  s.name = std::move(name);
  s.color = std::move(color);
  s.dashed = dashed;
  for (const auto& p : eval::relative_to_first(t.poses)) {
    s.x.push_back(p.x);
    s.y.push_back(p.y);
  }
  return s;
}

nlohmann::json flagged_json(const std::vector<eval::FlaggedScan>& flagged) {
  nlohmann::json scans = nlohmann::json::array();
  for (const auto& f : flagged)
    scans.push_back({{"index", f.index}, {"stamp_us", f.stamp_us}, {"faults", f.faults.names()}});
  return {{"count", flagged.size()}, {"scans", scans}};
}

}  // namespace

void check_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the output folder: " + ec.message());
  const auto probe = dir / ".bfar-write-check";
  try {
    io::write_text_atomically(probe, "");
  } catch (const IoError& e) {
    throw IoError(dir.string(), "cannot write into the output folder: " + e.problem());
  }
  std::filesystem::remove(probe, ec);
}

void write_run_outputs(const std::filesystem::path& dir, const RunOutputs& run, bool plot) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string(), "cannot create the output folder: " + ec.message());
  const auto& r = run.result;
  eval::write_trajectory(dir / "est_tum.txt", r.estimate, eval::TrajectoryFormat::tum);
  eval::write_trajectory(dir / "est_kitti.txt", r.estimate, eval::TrajectoryFormat::kitti);
  if (!r.ground_truth.empty()) {
    eval::write_trajectory(dir / "gt_tum.txt", r.ground_truth, eval::TrajectoryFormat::tum);
    eval::write_trajectory(dir / "gt_kitti.txt", r.ground_truth, eval::TrajectoryFormat::kitti);
  }
  nlohmann::json metrics = run.summary;
  metrics["evaluation"] = r.evaluation ? eval::to_json(*r.evaluation) : nlohmann::json(nullptr);
  metrics["gt_frames"] = r.ground_truth.size();
  metrics["keyframes"] = r.keyframes;
  metrics["surface_points_per_scan"] = r.mean_surface_points;
  metrics["flagged_scans"] = flagged_json(r.flagged);
  metrics["interrupted"] = r.cancelled;
  io::write_text_atomically(dir / "metrics.json", metrics.dump(2) + "\n");
  if (!plot || r.estimate.empty()) return;
  std::vector<eval::PlotSeries> series;
  if (!r.ground_truth.empty()) series.push_back(series_of(r.ground_truth, "ground truth", "black", true));
  series.push_back(series_of(r.estimate, "estimate (" + run.detector + ")", "#1f77b4", false));
  eval::PlotLabels labels;
  labels.title = run.sequence + ": " + run.description;
  eval::plot_trajectories(dir / "trajectory.png", series, labels);
}

}  // namespace bfar::cli
