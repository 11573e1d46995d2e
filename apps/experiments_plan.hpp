// `bfar experiments`: what is run, and running it.
//
// On each sequence (the built-in simulated ones, simulated_sequences.hpp, or
// dataset folders given with --sequences), the first `frames` scans, with the
// odometry preset (cfear3) and three detector families:
//   * BFAR over the paper's grid (paper §IV): CA over 10 training + 2 guard
//     cells per side (N = 20 in all) in the amplitude domain (the paper's
//     window, eval::GridSpec::paper_window), a = 0, 0.1, 0.25,
//     0.5, 1, 2, 3 on the window mean, b = 5, 10, 15, 20, 30, 40, 50, 60;
//     Pfa_ub shown in the paper's convention (1 + a)^-20 (README). Run as an
//     eval::Grid into OUT/grid.csv, so an interrupted run resumes.
//   * CA-CFAR (the paper's Fig. 2) at Pfa = 1e-1 ... 1e-6 for 5, 10 and 20
//     training cells per side (2 guard), in the power domain, where its Pfa
//     is exact for exponential speckle (a = scale_for_pfa_ub).
//   * k-strongest, the preset's CFEAR filter (cfear3: k = 40, z_min = 60).
// Every run is single-threaded; runs go in parallel on `threads` oneTBB
// workers over scans decoded once per sequence (eval/grid/scans.hpp).
// Results do not depend on the thread count.
//
// Default sizes (measured on the 2-core development machine, see README):
// 100 scans of urban, open and highway (91 scans), KITTI drift over 25, 50
// and 100 m segments every 4 frames (the sequences are 180-500 m long, the
// standard 100-800 m segments need the whole 500 m). --quick: urban and
// open, 40 scans, a 3 x 3 grid, CA-CFAR with N = 20 at 3 Pfa.
//
// Errors: ConfigError naming the option (--scenarios, --frames, ...);
// IoError from the sequences and the outputs; what the odometry throws.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bfar/eval/evaluation.hpp"
#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/runner.hpp"
#include "bfar/eval/grid/scans.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/detector_config.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::cli {

struct ExperimentsConfig {
  std::vector<std::string> scenarios = {"urban", "open", "highway"};
  std::vector<std::string> sequences;  ///< dataset folders; replace the scenarios when given
  std::size_t frames = 100;            ///< scans per sequence; 0 = all
  eval::EvaluationConfig evaluation = default_evaluation();
  std::string preset = "cfear3";
  std::vector<double> a = {0, 0.1, 0.25, 0.5, 1, 2, 3};
  std::vector<double> b = {5, 10, 15, 20, 30, 40, 50, 60};
  std::vector<double> cfar_pfa = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
  std::vector<int> cfar_train = {5, 10, 20};  ///< per side
  int threads = 0;                            ///< 0 = BFAR_THREADS or all cores
  bool restart = false;                       ///< discard OUT/grid.csv
  bool plots = true;                          ///< draw the figures (matplotlib)

  static eval::EvaluationConfig default_evaluation();
  /// The --quick sizes (see the file comment).
  static ExperimentsConfig quick();
};

/// One sequence of the experiments.
struct ExperimentSequence {
  std::string name;  ///< the scenario ("urban") or the folder name
  std::unique_ptr<io::Sequence> sequence;
  std::shared_ptr<eval::GridScans> scans;
  odometry::OdometryConfig odometry;  ///< the preset for its dataset
  std::size_t frames = 0;
};

/// A run outside the BFAR grid: one detector on one sequence.
struct ExperimentRun {
  std::string family;    ///< "cfar" or "kstrongest"
  std::string label;     ///< "CA-CFAR N=20" / "k-strongest k=40"
  DetectorConfig detector;
  int train = 0;         ///< CA-CFAR training cells per side
  double pfa = 0.0;      ///< CA-CFAR Pfa
  std::size_t sequence = 0;
  eval::GridRow row;     ///< its metrics (a = scale, b = offset, key unused)
};

struct ExperimentsData {
  ExperimentsConfig config;
  std::vector<ExperimentSequence> sequences;
  std::unique_ptr<eval::Grid> grid;
  eval::GridOutcome grid_outcome;
  std::vector<ExperimentRun> runs;  ///< CA-CFAR (train, pfa, sequence order), then k-strongest
  int threads = 1;
  double wall_s = 0.0;              ///< the runs (not the simulation)
};

/// Opens (simulating on first use) the sequences and sets up the grid and
/// the other runs; nothing is run yet.
ExperimentsData prepare_experiments(const ExperimentsConfig& config, bool quiet);

/// Runs what is left: the grid's pending jobs into `grid_csv` (resuming),
/// then the other runs; a progress bar on stderr unless `quiet`.
void run_experiments(ExperimentsData& data, const std::filesystem::path& grid_csv, bool quiet);

}  // namespace bfar::cli
