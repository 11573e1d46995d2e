// The figures of `bfar experiments` (experiments_report.hpp), drawn with
// matplotlib through eval/plot.hpp.
#include <algorithm>
#include <cmath>

#include "bfar/apps/experiments_render.hpp"
#include "bfar/core/error.hpp"
#include "bfar/eval/plot.hpp"

namespace bfar::cli {
namespace {

namespace fs = std::filesystem;
using eval::GridMetric;

constexpr GridMetric kMetrics[] = {GridMetric::trans, GridMetric::rot, GridMetric::ate};

// Whether a log scale can show every finite value.
bool all_positive(const std::vector<eval::NamedValues>& lines) {
  for (const auto& l : lines)
    for (double v : l.y)
      if (std::isfinite(v) && v <= 0.0) return false;
  return true;
}

}  // namespace

void write_experiments_figures(const ExperimentsAnalysis& a, const fs::path& out) {
  const ExperimentsData& d = a.data();
  const std::vector<std::size_t>& all = a.all();
  const std::vector<double>& pfas = a.pfas();
  const std::string n = std::to_string(d.sequences.size());
  {
    std::vector<eval::NamedValues> lines;
    for (int t : d.config.cfar_train) {
      eval::NamedValues l{"CA-CFAR, N = " + std::to_string(2 * t) + " (" + std::to_string(t) +
                              " + 2 guard per side)",
                          {}};
      for (double p : pfas) l.y.push_back(a.cfar(t, p, all).trans.value_or(std::nan("")));
      lines.push_back(std::move(l));
    }
    eval::plot_lines(out / "fig2_cfar_vs_pfa.png", pfas, lines,
                     {"CA-CFAR odometry error vs Pfa (power domain, mean of " + n + " sequences)",
                      "Pfa (design false-alarm probability)", "translation drift [%]"},
                     true, all_positive(lines));
  }
  const auto all_cells = a.cells(all);
  eval::GridHeatmapOptions h;
  h.axis = eval::GridAxis::pfa_ub;
  h.title = "BFAR translation drift [%] over Pfa_ub x b (mean of " + n + " sequences)";
  eval::plot_grid_heatmap(out / "error_surface.png", d.grid->spec(), all_cells, GridMetric::trans,
                          h);
  // Metrics vs Pfa_ub, one line per b; x ascending = a descending.
  std::vector<std::size_t> a_order(d.config.a.size());
  for (std::size_t i = 0; i < a_order.size(); ++i) a_order[i] = i;
  std::sort(a_order.begin(), a_order.end(),
            [&](std::size_t x, std::size_t y) { return d.config.a[x] > d.config.a[y]; });
  std::vector<double> x;
  for (std::size_t i : a_order) x.push_back(a.pfa_ub(d.config.a[i]));
  const std::size_t nb = d.config.b.size();
  for (GridMetric m : kMetrics) {
    std::vector<eval::NamedValues> lines;
    for (std::size_t ib = 0; ib < nb; ++ib) {
      eval::NamedValues l{"b = " + number_text(d.config.b[ib]), {}};
      for (std::size_t ia : a_order)
        l.y.push_back(metrics_of(all_cells[ia * nb + ib]).get(m).value_or(std::nan("")));
      lines.push_back(std::move(l));
    }
    eval::plot_lines(out / ("metrics_vs_pfa_ub_" + std::string(eval::to_string(m)) + ".png"), x,
                     lines,
                     {"BFAR " + eval::metric_label(m) + " vs Pfa_ub (mean of " + n +
                          " sequences)",
                      eval::axis_label(d.grid->spec(), true), eval::metric_label(m)},
                     true, all_positive(lines));
  }
}

}  // namespace bfar::cli
