// Odometry and the one-call sequence run with its metrics.
//
// The odometry settings come from a preset (odometry::preset(name, dataset))
// with the detector and the backend replaced (OdometryConfig::features) and
// CFEAR's r, f, s and cost, and the keyframes' own grid, set on top
// (odometry::PresetOverrides; keywords grid_resolution_m, resample_factor,
// keyframe_resample_factor, window_size, cost, named as the config's fields
// so that a ConfigError names the keyword).
#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string_view>
#include <string>
#include <vector>

#include "bfar/core/error.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/odometry/odometry.hpp"
#include "detector.hpp"
#include "io.hpp"
#include "scan.hpp"

namespace bfar::python {
namespace {

struct Overrides {
  std::optional<double> grid_resolution_m, resample_factor, keyframe_resample_factor;
  std::optional<int> window_size;
  std::optional<std::string> cost;
};

odometry::OdometryConfig make_config(const std::string& preset, const std::string& dataset,
                                     nb::handle detector, std::optional<std::string> backend,
                                     const Overrides& o) {
  odometry::OdometryConfig config = odometry::preset(preset, dataset);
  if (!detector.is_none()) config.features.detector = config_of(detector);
  if (backend) config.features.backend = *backend;
  odometry::PresetOverrides overrides{o.grid_resolution_m, o.resample_factor,
                                      o.keyframe_resample_factor, o.window_size, std::nullopt};
  if (o.cost) overrides.cost = odometry::parse_cost(*o.cost, "cost");
  odometry::apply(overrides, config);  // validates the surface, registration and keyframes
  odometry::validate(config.features);
  return config;
}

// The set faults' names (odometry/scan_faults.hpp), as a list.
nb::list fault_names(const odometry::ScanFaults& faults) {
  nb::list out;
  for (const std::string_view name : faults.list()) out.append(nb::str(name.data(), name.size()));
  return out;
}

nb::object step_record(const odometry::OdometryStep& s) {
  nb::dict d;
  d["index"] = s.index;
  d["stamp_us"] = s.stamp_us;
  d["reference_us"] = s.reference_us;
  d["pose"] = pose_tuple(s.pose);
  d["relative"] = pose_tuple(s.relative);
  d["velocity"] = nb::make_tuple(s.velocity.vx, s.velocity.vy, s.velocity.omega);
  d["degenerate"] = s.degenerate;
  d["keyframe"] = s.keyframe;
  d["faults"] = fault_names(s.faults);
  d["status"] = std::string(odometry::to_string(s.registration.status));
  d["converged"] = s.registration.converged;
  d["rounds"] = s.registration.rounds;
  d["iterations"] = s.registration.iterations;
  d["correspondences"] = s.registration.correspondences;
  d["inliers"] = s.registration.inliers;
  d["final_cost"] = s.registration.final_cost;
  d["points"] = s.points;
  d["surface_points"] = s.surface_points;
  nb::dict t;
  t["detect"] = s.timings.detect_ms;
  t["points"] = s.timings.points_ms;
  t["motion_comp"] = s.timings.motion_comp_ms;
  t["surface"] = s.timings.surface_ms;
  t["registration"] = s.timings.registration_ms;
  t["total"] = s.timings.total_ms;
  d["timings_ms"] = t;
  return record(d);
}

// (n, 3) x, y, yaw and the int64 stamps of a trajectory.
nb::object poses_array(const eval::Trajectory& t) {
  std::vector<double> table;
  table.reserve(t.size() * 3);
  for (const auto& p : t.poses) table.insert(table.end(), {p.x, p.y, p.yaw});
  return nb::cast(to_numpy(std::move(table), {t.size(), 3}));
}

nb::object metrics_record(const std::optional<eval::SequenceEvaluation>& e) {
  if (!e) return nb::none();
  nb::dict d;
  d["frames"] = e->frames;
  d["length_m"] = e->length_m;
  d["drift_trans_pct"] = e->drift.overall.trans_err_pct;
  d["drift_rot_deg_per_100m"] = e->drift.overall.rot_err_deg_per_100m;
  d["drift_segments"] = e->drift.overall.segments;
  d["ate_m"] = e->ate.rmse_m;
  d["ate_unaligned_m"] = e->ate_unaligned.rmse_m;
  if (e->rpe) {
    d["rpe_trans_rmse_m"] = e->rpe->trans_rmse_m;
    d["rpe_rot_rmse_deg"] = e->rpe->rot_rmse_deg;
    d["rpe_trans_mean_pct"] = e->rpe->trans_mean_pct;
  } else {
    d["rpe_trans_rmse_m"] = d["rpe_rot_rmse_deg"] = d["rpe_trans_mean_pct"] = nb::none();
  }
  return record(d);
}

class PyOdometry {
 public:
  explicit PyOdometry(const odometry::OdometryConfig& config) : odometry_(config) {}

  nb::object process(nb::handle scan, std::optional<std::int64_t> stamp_us,
                     std::optional<double> resolution) {
    ScanInput input = scan_input(scan, resolution, "scan");
    std::optional<std::int64_t> stamp = stamp_us;
    if (!stamp && nb::isinstance<PyScan>(scan)) stamp = nb::cast<const PyScan&>(scan).stamp_us;
    if (!stamp) throw ConfigError("stamp_us", "None", "a numpy scan needs its stamp in µs");
    if (!input.resolution)
      throw ConfigError("resolution", "None", "odometry needs the bin size in metres");
    odometry::OdometryStep step;
    {
      nb::gil_scoped_release release;
      std::lock_guard lock(mutex_);
      step = std::visit([&](const auto& view) { return odometry_.process(view, *stamp); }, input.view);
    }
    return step_record(step);
  }
  void reset() {
    std::lock_guard lock(mutex_);
    odometry_.reset();
  }
  nb::tuple pose() const { return pose_tuple(odometry_.pose()); }
  std::size_t scans() const { return odometry_.scans(); }

 private:
  odometry::Odometry odometry_;
  std::mutex mutex_;
};

nb::object run(nb::handle sequence, const std::string& preset, std::optional<std::string> dataset,
               nb::handle detector, std::optional<std::string> backend,
               std::optional<double> grid_resolution_m, std::optional<double> resample_factor,
               std::optional<double> keyframe_resample_factor, std::optional<int> window_size,
               std::optional<std::string> cost, std::size_t threads, std::size_t begin, std::optional<std::size_t> end,
               std::size_t every, std::optional<std::vector<double>> lengths_m,
               std::optional<int> step, bool skip_bad) {
  std::optional<PySequence> opened;
  const PySequence* seq = nullptr;
  if (nb::isinstance<PySequence>(sequence)) {
    seq = &nb::cast<const PySequence&>(sequence);
  } else {
    opened.emplace(nb::cast<std::filesystem::path>(sequence), std::nullopt, std::nullopt);
    seq = &*opened;
  }
  eval::RunOptions options;
  options.odometry = make_config(preset, dataset.value_or(io::to_string(seq->sequence.format())),
                                 detector, backend,
                                 {grid_resolution_m, resample_factor, keyframe_resample_factor,
                                  window_size, cost});
  options.threads = threads;
  options.begin = begin;
  options.end = end;
  options.every = every;
  options.skip_bad = skip_bad;
  if (lengths_m) options.evaluation.drift.lengths_m = *lengths_m;
  if (step) options.evaluation.drift.step = *step;
  eval::RunResult r;
  {
    nb::gil_scoped_release release;
    r = eval::run_sequence(seq->sequence, options);
  }
  nb::dict d;
  d["sequence"] = r.sequence;
  d["poses"] = poses_array(r.estimate);
  d["stamps_us"] = nb::cast(to_numpy(std::move(r.estimate.stamps_us)));
  d["ground_truth"] = poses_array(r.ground_truth);
  d["ground_truth_stamps_us"] = nb::cast(to_numpy(std::move(r.ground_truth.stamps_us)));
  d["frames"] = r.frames;
  d["degenerate"] = r.degenerate;
  d["keyframes"] = r.keyframes;
  d["mean_detections"] = r.mean_detections;
  d["mean_surface_points"] = r.mean_surface_points;
  d["hz"] = r.hz;
  d["wall_s"] = r.wall_s;
  d["metrics"] = metrics_record(r.evaluation);
  nb::list flagged;
  for (const auto& f : r.flagged) {
    nb::dict scan;
    scan["index"] = f.index;
    scan["stamp_us"] = f.stamp_us;
    scan["faults"] = fault_names(f.faults);
    flagged.append(record(scan));
  }
  d["flagged"] = flagged;
  nb::list skipped;
  for (const auto& k : r.skipped) {
    nb::dict scan;
    scan["index"] = k.index;
    scan["path"] = k.path.string();
    scan["reason"] = k.reason;
    skipped.append(record(scan));
  }
  d["skipped"] = skipped;
  return record(d);
}

}  // namespace

void bind_odometry(nb::module_& m) {
  nb::class_<PyOdometry>(m, "Odometry",
                         "CFEAR-style radar odometry (odometry/odometry.hpp) from a published "
                         "preset: cfear1 | cfear2 | cfear3 for dataset oxford | mulran | boreas. "
                         "detector: a bfar.Detector replacing the preset's; backend: its backend "
                         "name. grid_resolution_m, resample_factor, window_size, cost: CFEAR's r, "
                         "f, s and residual (p2l | p2d | p2p) instead of the preset's (r is also "
                         "the association distance); keyframe_resample_factor: the keyframes' own "
                         "sampling grid r / F (0: f). Feed scans in order with process().")
      .def(
          "__init__",
          [](PyOdometry* self, const std::string& preset, const std::string& dataset,
             nb::handle detector, std::optional<std::string> backend,
             std::optional<double> grid_resolution_m, std::optional<double> resample_factor,
             std::optional<double> keyframe_resample_factor, std::optional<int> window_size,
             std::optional<std::string> cost) {
            new (self) PyOdometry(make_config(preset, dataset, detector, backend,
                                              {grid_resolution_m, resample_factor,
                                               keyframe_resample_factor, window_size, cost}));
          },
          nb::arg("preset") = "cfear3", nb::kw_only(), nb::arg("dataset") = "oxford",
          nb::arg("detector") = nb::none(), nb::arg("backend") = nb::none(),
          nb::arg("grid_resolution_m") = nb::none(), nb::arg("resample_factor") = nb::none(),
          nb::arg("keyframe_resample_factor") = nb::none(), nb::arg("window_size") = nb::none(),
          nb::arg("cost") = nb::none())
      .def("process", &PyOdometry::process, nb::arg("scan"), nb::arg("stamp_us") = nb::none(),
           nb::kw_only(), nb::arg("resolution") = nb::none(),
           "Processes the next scan (a bfar.Scan, or a 2-D array with stamp_us and resolution). "
           "Releases the GIL. Returns a record: index, stamp_us, reference_us, pose and relative "
           "(x, y, yaw), velocity (vx, vy, omega), degenerate, keyframe, faults (the names of "
           "the scan's faults: blank, saturated, invalid_azimuths, azimuth_order, duplicate; "
           "a flagged scan's pose is the prediction), status, converged, rounds, iterations, "
           "correspondences, inliers, final_cost, points, surface_points, timings_ms.")
      .def("reset", &PyOdometry::reset, "Back to the state before the first scan.")
      .def_prop_ro("pose", &PyOdometry::pose, "T_{world<-last scan} as (x, y, yaw).")
      .def_prop_ro("scans", &PyOdometry::scans, "Scans processed.");

  m.def("run_odometry", &run, nb::arg("sequence"), nb::kw_only(), nb::arg("preset") = "cfear3",
        nb::arg("dataset") = nb::none(), nb::arg("detector") = nb::none(),
        nb::arg("backend") = nb::none(), nb::arg("grid_resolution_m") = nb::none(),
        nb::arg("resample_factor") = nb::none(), nb::arg("keyframe_resample_factor") = nb::none(),
        nb::arg("window_size") = nb::none(), nb::arg("cost") = nb::none(), nb::arg("threads") = 1,
        nb::arg("begin") = 0,
        nb::arg("end") = nb::none(), nb::arg("every") = 1, nb::arg("lengths_m") = nb::none(),
        nb::arg("step") = nb::none(),
        nb::arg("skip_bad") = false,
        "Runs odometry over a whole sequence (a path or a bfar.Sequence; eval/sequence_run.hpp) "
        "with `threads` detection workers, and evaluates it against the ground truth. dataset: "
        "the preset's dataset (None: the sequence's format). grid_resolution_m, "
        "resample_factor, keyframe_resample_factor, window_size, cost: as for Odometry. begin / "
        "end / every: scans begin, "
        "begin + every, ... before end (every > 1: a lower frame rate, the ground truth composed "
        "across the skipped scans). lengths_m / step: KITTI drift "
        "segment lengths and start step. skip_bad: skip a scan that cannot be read or that the "
        "odometry rejects (its stamps out of order), listing it in `skipped`, instead of "
        "raising (IoError / InputError naming the file). Releases the GIL. Returns a record: "
        "poses (n, 3), "
        "stamps_us, ground_truth (m, 3), ground_truth_stamps_us, frames, degenerate, keyframes, "
        "mean_detections, mean_surface_points, hz, wall_s and metrics (None without ground "
        "truth): drift_trans_pct, drift_rot_deg_per_100m, drift_segments, ate_m, "
        "ate_unaligned_m, rpe_trans_rmse_m, rpe_rot_rmse_deg, rpe_trans_mean_pct, length_m; "
        "flagged (a record per scan with a fault: index, stamp_us, faults) and skipped (a "
        "record per scan that could not be read: index, path, reason).");
}

}  // namespace bfar::python
