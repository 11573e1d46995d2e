// `bfar experiments`: the outputs — CSV tables, figures (matplotlib through
// eval/plot.hpp) and a Markdown report — from the finished runs: the numbers
// from experiments_analysis.hpp, rendered by experiments_render.hpp.
//
// In OUT (every file written atomically):
//   grid.csv                    the BFAR grid, one row per (a, b, sequence) job
//   error_surface.csv           per cell: a, Pfa_ub (paper's (1 + a)^-20), b, the
//                               metrics as means over the sequences
//   error_surface.png           heat map of the translation drift over Pfa_ub x b
//   metrics_vs_pfa_ub_{trans,rot,ate}.png   drift / rotation drift / ATE vs
//                               Pfa_ub, one line per b
//   cfar_vs_pfa.csv             CA-CFAR runs, one row per (N, Pfa, sequence)
//   fig2_cfar_vs_pfa.png        translation drift vs Pfa, one line per window
//                               size (the paper's Fig. 2)
//   comparison.csv              every detector's best parameters and the
//                               fixed ones, per sequence
//   crossval.csv                learn on one sequence, test on the others
//   report.md                   all of it, with the figures, the learned
//                               (a, b) and the paper's qualitative findings
//                               checked against these numbers
// Metrics are means over sequences (each sequence weighted equally).
// Learning picks the smallest mean translation drift (ties: the first in
// grid / list order).
//
// Errors: IoError naming a file that cannot be written, or when python3
// with matplotlib is missing (the CSVs are written first).
#pragma once

#include <filesystem>
#include <string>

#include "bfar/apps/experiments_plan.hpp"

namespace bfar::cli {

/// The key numbers of the report, for the command's summary on stdout.
struct ExperimentsSummary {
  std::string learned;          ///< "a = 1, b = 20 (Pfa_ub 9.5e-07)"
  std::string crossval;         ///< one line per detector: mean test drift over folds
  std::string findings;         ///< one line per finding, "reproduced" or not
};

/// Writes everything listed above into `out` (which must exist).
ExperimentsSummary write_experiments_report(const ExperimentsData& data,
                                            const std::filesystem::path& out);

}  // namespace bfar::cli
