#include "bfar/eval/grid/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bfar/eval/plot.hpp"
#include "bfar/core/error.hpp"

namespace bfar::eval {
namespace {

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// Mean of the values, or nullopt if any is missing (see the header).
std::optional<double> mean_of(const std::vector<GridRow>& rows,
                              std::optional<double> GridRow::*field) {
  if (rows.empty()) return std::nullopt;
  double sum = 0.0;
  for (const GridRow& r : rows) {
    if (!(r.*field)) return std::nullopt;
    sum += *(r.*field);
  }
  return sum / static_cast<double>(rows.size());
}

// Sorted distinct values and the position of each input value among them.
std::vector<double> sorted_unique(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  return values;
}

std::size_t position(const std::vector<double>& sorted, double v) {
  return static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), v) -
                                  sorted.begin());
}

}  // namespace

std::vector<GridCell> grid_cells(const Grid& grid, std::span<const GridRow> rows,
                                 const std::vector<std::size_t>& sequences) {
  if (rows.size() != grid.jobs())
    throw InputError("grid results: " + std::to_string(rows.size()) + " rows for " +
                     std::to_string(grid.jobs()) + " jobs");
  std::vector<std::size_t> chosen = sequences;
  if (chosen.empty())
    for (std::size_t s = 0; s < grid.sequences(); ++s) chosen.push_back(s);
  for (std::size_t s : chosen)
    if (s >= grid.sequences())
      throw InputError("grid results: sequence " + std::to_string(s) + " does not exist");
  std::vector<GridCell> cells;
  cells.reserve(grid.points().size());
  for (std::size_t p = 0; p < grid.points().size(); ++p) {
    GridCell cell;
    cell.point = grid.points()[p];
    for (std::size_t s : chosen) {
      const std::size_t job = p * grid.sequences() + s;
      if (!rows[job].same_key(grid.key_row(job)))
        throw InputError("grid results: row " + std::to_string(job) + " is not job " +
                         std::to_string(job) + " (rows must be in job order)");
      cell.rows.push_back(rows[job]);
    }
    cell.trans_err_pct = mean_of(cell.rows, &GridRow::trans_err_pct);
    cell.rot_err_deg_per_100m = mean_of(cell.rows, &GridRow::rot_err_deg_per_100m);
    cell.ate_m = mean_of(cell.rows, &GridRow::ate_m);
    cells.push_back(std::move(cell));
  }
  return cells;
}

std::optional<double> metric_value(const GridCell& cell, GridMetric metric) {
  switch (metric) {
    case GridMetric::trans: return cell.trans_err_pct;
    case GridMetric::rot: return cell.rot_err_deg_per_100m;
    case GridMetric::ate: return cell.ate_m;
  }
  return std::nullopt;
}

std::optional<double> metric_value(const GridRow& row, GridMetric metric) {
  switch (metric) {
    case GridMetric::trans: return row.trans_err_pct;
    case GridMetric::rot: return row.rot_err_deg_per_100m;
    case GridMetric::ate: return row.ate_m;
  }
  return std::nullopt;
}

std::optional<std::size_t> best_cell(std::span<const GridCell> cells, GridMetric metric) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto v = metric_value(cells[i], metric);
    if (v && (!best || *v < *metric_value(cells[*best], metric))) best = i;
  }
  return best;
}

void plot_grid_heatmap(const std::filesystem::path& target, const GridSpec& spec,
                       std::span<const GridCell> cells, GridMetric metric,
                       const GridHeatmapOptions& options) {
  if (!best_cell(cells, metric))
    throw InputError("grid heat map: no cell has a value of " + metric_label(metric));
  const bool pfa_axis = options.axis == GridAxis::pfa_ub ||
                        (options.axis == GridAxis::automatic && !spec.pfa_ub.empty());
  const auto x_of = [&](const GridCell& c) {
    if (!pfa_axis) return c.point.a;
    return c.point.pfa_ub ? *c.point.pfa_ub : pfa_ub_of(spec, c.point.a);
  };
  std::vector<double> xs, ys;
  for (const GridCell& c : cells) {
    xs.push_back(x_of(c));
    ys.push_back(c.point.b);
  }
  const std::vector<double> x = sorted_unique(xs), y = sorted_unique(ys);
  std::vector<double> z(x.size() * y.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (const auto v = metric_value(cells[i], metric))
      z[position(y, ys[i]) * x.size() + position(x, xs[i])] = *v;

  HeatmapOptions h;
  h.labels.title = options.title.empty()
                       ? metric_label(metric) + " over the (" + (pfa_axis ? "Pfa_ub" : "a") +
                             ", b) grid"
                       : options.title;
  h.labels.x_label = axis_label(spec, pfa_axis);
  h.labels.y_label = "b (offset, " + std::string(to_string(spec.detector.domain)) +
                     (spec.detector.domain == Domain::raw ? " counts)" : " units)");
  h.colorbar_label = metric_label(metric);
  h.log_x = pfa_axis;
  h.best = BestCell::lowest;
  h.annotate = x.size() <= 15 && y.size() <= 15;
  plot_heatmap(target, x, y, z, h);
}

nlohmann::json to_json(const GridCell& cell) {
  nlohmann::json sequences = nlohmann::json::array();
  for (const GridRow& r : cell.rows)
    sequences.push_back({{"sequence", r.sequence},
                         {"trans_err_pct", number_or_null(r.trans_err_pct)},
                         {"rot_err_deg_per_100m", number_or_null(r.rot_err_deg_per_100m)},
                         {"ate_m", number_or_null(r.ate_m)},
                         {"ate_unaligned_m", number_or_null(r.ate_unaligned_m)},
                         {"frames", r.frames},
                         {"degenerate", r.degenerate},
                         {"detections_per_scan", r.detections_per_scan},
                         {"hz", r.hz},
                         {"fingerprint", r.fingerprint}});
  return {{"a", cell.point.a},
          {"b", cell.point.b},
          {"pfa_ub", number_or_null(cell.point.pfa_ub)},
          {"trans_err_pct", number_or_null(cell.trans_err_pct)},
          {"rot_err_deg_per_100m", number_or_null(cell.rot_err_deg_per_100m)},
          {"ate_m", number_or_null(cell.ate_m)},
          {"sequences", sequences}};
}

nlohmann::json grid_json(const Grid& grid, const GridOutcome& outcome, GridMetric metric) {
  const std::vector<GridCell> cells = grid_cells(grid, outcome.rows);
  nlohmann::json results = nlohmann::json::array();
  for (const GridCell& c : cells) results.push_back(to_json(c));
  const auto best = best_cell(cells, metric);
  nlohmann::json names = nlohmann::json::array();
  for (std::size_t s = 0; s < grid.sequences(); ++s) names.push_back(grid.sequence_name(s));
  return {{"results", results},
          {"best", best ? to_json(cells[*best]) : nlohmann::json(nullptr)},
          {"metric", std::string(to_string(metric))},
          {"aggregation", "mean of sequences"},
          {"pfa_convention", grid.spec().pfa_ub.empty()
                                 ? nlohmann::json(nullptr)
                                 : nlohmann::json(std::string(to_string(grid.spec().pfa_convention)))},
          {"detector", describe_window(grid.spec().detector)},
          {"sequences", names},
          {"jobs_total", outcome.jobs_total},
          {"jobs_run", outcome.jobs_run},
          {"jobs_reused", outcome.jobs_total - outcome.jobs_run},
          {"workers", outcome.workers},
          {"wall_s", outcome.wall_s}};
}

}  // namespace bfar::eval
