// Trajectory metrics on arrays: KITTI drift, ATE and RPE (eval/) over (n, 3)
// float64 arrays of absolute poses (x, y, yaw), row i of both arrays the same
// frame. The C++ evaluation does the work; this file only converts.
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bfar/core/error.hpp"
#include "bfar/eval/ate.hpp"
#include "bfar/eval/kitti_drift.hpp"
#include "bfar/eval/rpe.hpp"
#include "bfar/eval/trajectory.hpp"
#include "bindings.hpp"

namespace bfar::python {
namespace {

using PoseArray = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;

std::vector<io::Pose2> poses_of(const PoseArray& a) {
  std::vector<io::Pose2> poses(a.shape(0));
  const double* v = a.data();
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
  return poses;
}

/// Both trajectories, checked as the C++ metrics check them (same length, finite).
std::pair<std::vector<io::Pose2>, std::vector<io::Pose2>> paired(const PoseArray& estimate,
                                                                const PoseArray& ground_truth,
                                                                const char* metric) {
  auto e = poses_of(estimate);
  auto g = poses_of(ground_truth);
  eval::check_paired(e, g, metric);
  return {std::move(e), std::move(g)};
}

nb::dict stats_dict(const eval::DriftStats& s) {
  nb::dict d;
  d["segments"] = s.segments;
  d["trans_err_pct"] = s.trans_err_pct;
  d["rot_err_deg_per_100m"] = s.rot_err_deg_per_100m;
  return d;
}

nb::object drift(const PoseArray& estimate, const PoseArray& ground_truth,
                 std::optional<std::vector<double>> lengths_m, int step) {
  auto [e, g] = paired(estimate, ground_truth, "kitti_drift");
  eval::DriftConfig config;
  if (lengths_m) config.lengths_m = *lengths_m;
  config.step = step;
  eval::validate(config);
  eval::SequenceDrift r;
  {
    nb::gil_scoped_release release;
    r = eval::kitti_drift(e, g, config);
  }
  nb::dict d = stats_dict(r.overall);
  d["path_length_m"] = r.path_length_m;
  nb::list per_length;
  for (const auto& l : r.per_length) {
    nb::dict row = stats_dict(l.stats);
    row["length_m"] = l.length_m;
    per_length.append(record(row));
  }
  d["per_length"] = per_length;
  return record(d);
}

nb::object ate(const PoseArray& estimate, const PoseArray& ground_truth, bool align) {
  auto [e, g] = paired(estimate, ground_truth, "ate");
  eval::AteResult r = align ? eval::ate_aligned(e, g) : eval::ate_unaligned(e, g);
  nb::dict d;
  d["frames"] = r.frames;
  d["rmse_m"] = r.rmse_m;
  d["mean_m"] = r.mean_m;
  d["max_m"] = r.max_m;
  d["alignment"] = pose_tuple(r.alignment);
  d["errors_m"] = nb::cast(to_numpy(std::move(r.errors_m)));
  return record(d);
}

nb::object rpe(const PoseArray& estimate, const PoseArray& ground_truth, std::size_t delta) {
  auto [e, g] = paired(estimate, ground_truth, "rpe");
  if (delta == 0) throw ConfigError("delta", "0", "must be at least 1");
  auto r = eval::rpe(e, g, delta);
  if (!r) return nb::none();
  nb::dict d;
  d["delta"] = r->delta;
  d["pairs"] = r->pairs;
  d["trans_mean_m"] = r->trans_mean_m;
  d["trans_rmse_m"] = r->trans_rmse_m;
  d["trans_max_m"] = r->trans_max_m;
  d["trans_mean_pct"] = r->trans_mean_pct;
  d["trans_max_pct"] = r->trans_max_pct;
  d["rot_mean_deg"] = r->rot_mean_deg;
  d["rot_rmse_deg"] = r->rot_rmse_deg;
  d["rot_max_deg"] = r->rot_max_deg;
  d["trans_m"] = nb::cast(to_numpy(std::move(r->trans_m)));
  d["rot_deg"] = nb::cast(to_numpy(std::move(r->rot_deg)));
  d["motion_m"] = nb::cast(to_numpy(std::move(r->motion_m)));
  return record(d);
}

}  // namespace

void bind_evaluation(nb::module_& m) {
  m.def("kitti_drift", &drift, nb::arg("estimate"), nb::arg("ground_truth"), nb::kw_only(),
        nb::arg("lengths_m") = nb::none(), nb::arg("step") = 10,
        "KITTI drift of an estimate against its ground truth, both (n, 3) float64 arrays of "
        "absolute poses (x, y, yaw), row i the same frame: segments of lengths_m (default 100 to "
        "800 m) along the ground-truth path, one start every `step` frames. Returns segments, "
        "trans_err_pct and rot_err_deg_per_100m (None without segments), path_length_m and "
        "per_length (one record per length).");
  m.def("ate", &ate, nb::arg("estimate"), nb::arg("ground_truth"), nb::kw_only(),
        nb::arg("align") = true,
        "Absolute trajectory error of (n, 3) pose arrays (x, y, yaw): RMSE of the positions after "
        "the least-squares SE(2) alignment (align=False: as given). Returns frames, rmse_m, "
        "mean_m, max_m, alignment (x, y, yaw) and errors_m per frame.");
  m.def("rpe", &rpe, nb::arg("estimate"), nb::arg("ground_truth"), nb::kw_only(),
        nb::arg("delta") = 1,
        "Relative pose error over frame pairs (k, k + delta) of (n, 3) pose arrays: mean, RMSE "
        "and worst translation (m, and % of the ground truth's motion) and rotation (degrees), "
        "and the per-pair arrays; None when there are fewer than delta + 1 frames.");
}

}  // namespace bfar::python
