// The files `bfar odometry` writes for one run (sequence, detector), in one
// folder: est_tum.txt and est_kitti.txt (one pose per scan, T_{first<-i},
// TUM stamped with the scan's time in seconds), gt_tum.txt and gt_kitti.txt
// (the scans that have ground truth, in the dataset's own convention, so
// est and gt compare directly), metrics.json, and trajectory.png (estimate
// over ground truth, top view, both relative to their first pose). Each file
// is written atomically; the folder is created if missing. metrics.json
// lists the scans the odometry flagged (`flagged_scans`, scan_faults.hpp)
// and says whether the run was interrupted (`interrupted`: the files then
// hold the scans done before Ctrl-C).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bfar/eval/sequence_run.hpp"

namespace bfar::cli {

struct RunOutputs {
  std::string sequence;
  std::string detector;
  std::string description;
  const eval::RunResult& result;
  nlohmann::json summary;  ///< the run's line of `--json`
};

/// Creates `dir` and writes (and removes) a probe file in it, so that an
/// unwritable --out fails before a long run, not after it. Throws IoError
/// naming `dir`.
void check_output_folder(const std::filesystem::path& dir);

/// Throws IoError naming the file that cannot be written.
void write_run_outputs(const std::filesystem::path& dir, const RunOutputs& run, bool plot);

}  // namespace bfar::cli
