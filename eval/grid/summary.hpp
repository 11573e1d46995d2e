// What a finished grid says: each cell's metrics over the training
// sequences, the best cell, the heat map of the paper's error-surface figure
// and the JSON summary `bfar grid --json` prints.
//
// Aggregation: a cell's metric is the *mean over the training sequences* of
// the per-sequence values (the CFEAR / pyboreas way, each sequence weighted
// equally whatever its length); if any of those sequences has no value (too
// short for a drift segment, no ground truth), the cell has none. The best
// cell has the smallest value of the chosen metric; ties go to the first in
// grid order (grid_points()); cells without a value never win.
//
// Errors: grid_cells throws InputError when `rows` is not one row per job of
// `grid` in job order, or a sequence index is out of range; plot_grid_heatmap
// throws as eval::plot_heatmap (IoError when python3/matplotlib is missing,
// ...) and InputError when no cell has a value. Thread-safe.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/runner.hpp"
#include "bfar/eval/grid/spec.hpp"

namespace bfar::eval {

struct GridCell {
  GridPoint point;
  std::optional<double> trans_err_pct, rot_err_deg_per_100m, ate_m;  ///< means over sequences
  std::vector<GridRow> rows;  ///< the per-sequence rows it averages
};

/// One cell per grid point (grid order), averaging the rows of the sequences
/// `sequences` (indices into grid.setup().sequences; empty = all).
std::vector<GridCell> grid_cells(const Grid& grid, std::span<const GridRow> rows,
                                 const std::vector<std::size_t>& sequences = {});

std::optional<double> metric_value(const GridCell& cell, GridMetric metric);
std::optional<double> metric_value(const GridRow& row, GridMetric metric);

/// Index of the best cell (see above), nullopt when no cell has a value.
std::optional<std::size_t> best_cell(std::span<const GridCell> cells, GridMetric metric);

/// The heat map's x axis: the a values, or the Pfa_ub of each a under the
/// spec's convention (pfa_ub_of). automatic: Pfa_ub for a Pfa_ub grid, a otherwise.
enum class GridAxis { automatic, a, pfa_ub };

struct GridHeatmapOptions {
  GridAxis axis = GridAxis::automatic;
  std::string title;  ///< "" = "<metric> over the (a, b) grid"
};

/// The metric over (x, b) as a heat map with the best cell starred and each
/// cell's value printed; x on a log axis for Pfa_ub. Cells are sorted by x
/// and b ascending; a cell without a value is blank.
void plot_grid_heatmap(const std::filesystem::path& target, const GridSpec& spec,
                       std::span<const GridCell> cells, GridMetric metric,
                       const GridHeatmapOptions& options = {});

/// {"a", "b", "pfa_ub", "trans_err_pct", "rot_err_deg_per_100m", "ate_m",
///  "sequences": [{"sequence", "trans_err_pct", ..., "frames", "hz"}]}
/// (undefined values null).
nlohmann::json to_json(const GridCell& cell);

/// {"results": [cell...], "best": cell | null, "metric", "aggregation":
///  "mean of sequences", "sequences": [names], "jobs_total", "jobs_run",
///  "jobs_reused", "workers", "wall_s"}.
nlohmann::json grid_json(const Grid& grid, const GridOutcome& outcome, GridMetric metric);

}  // namespace bfar::eval
