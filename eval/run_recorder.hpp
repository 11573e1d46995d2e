// Turns an Odometry's steps into a RunResult, scan by scan: the estimate,
// the ground truth of the scans that have it, the counts and stage means,
// and finally the evaluation. Shared by run_sequence (streamed scans) and
// run_on_scans (the grid's cached scans) so both report exactly alike.
// Not thread-safe; one per run.
#pragma once

#include "bfar/eval/evaluation.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/odometry/odometry.hpp"

namespace bfar::eval {

class RunRecorder {
 public:
  RunRecorder(const io::Sequence& sequence, RunResult& result) : sequence_(sequence), r_(result) {}

  void record(const io::SequenceScan& scan, const odometry::OdometryStep& step) {
    r_.estimate.stamps_us.push_back(scan.stamp_us);
    r_.estimate.poses.push_back(step.pose);
    if (const auto& gt = sequence_.absolute_pose(scan.index)) {
      r_.ground_truth.stamps_us.push_back(scan.stamp_us);
      r_.ground_truth.poses.push_back(*gt);
      gt_estimate_.stamps_us.push_back(scan.stamp_us);
      gt_estimate_.poses.push_back(step.pose);
    }
    if (step.faults.any()) r_.flagged.push_back({scan.index, scan.stamp_us, step.faults});
    ++r_.frames;
    r_.degenerate += step.degenerate ? 1 : 0;
    r_.keyframes += step.keyframe ? 1 : 0;
    detections_ += static_cast<double>(step.points);
    surface_ += static_cast<double>(step.surface_points);
    sums_ += step.timings;
  }

  void finish(const EvaluationConfig& evaluation) {
    const double n = r_.frames == 0 ? 1.0 : static_cast<double>(r_.frames);
    r_.mean_detections = detections_ / n;
    r_.mean_surface_points = surface_ / n;
    r_.stage_ms = sums_ / n;
    r_.hz = r_.stage_ms.total_ms > 0.0 ? 1000.0 / r_.stage_ms.total_ms : 0.0;
    // The estimate on the scans that have ground truth, paired by stamp.
    if (gt_estimate_.size() >= 2)
      r_.evaluation = evaluate_sequence(gt_estimate_, r_.ground_truth, evaluation,
                                        r_.sequence + " (estimate)", r_.sequence + " (ground truth)");
  }

 private:
  const io::Sequence& sequence_;
  RunResult& r_;
  Trajectory gt_estimate_;
  double detections_ = 0.0, surface_ = 0.0;
  odometry::StageTimings sums_;
};

}  // namespace bfar::eval
