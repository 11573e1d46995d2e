// The CSV tables of `bfar experiments` (experiments_report.hpp).
#include <algorithm>

#include "bfar/apps/experiments_render.hpp"
#include "bfar/core/error.hpp"
#include "bfar/io/atomic_file.hpp"

namespace bfar::cli {
namespace {

namespace fs = std::filesystem;
using eval::GridMetric;

std::string crossval_csv(const ExperimentsAnalysis& a) {
  const ExperimentsData& d = a.data();
  std::string csv =
      "train_sequence,test_sequences,detector,learned,trans_err_pct,rot_err_deg_per_100m,"
      "ate_m\n";
  for (const Fold& f : a.folds()) {
    std::string tests = names(a, f.test);
    std::replace(tests.begin(), tests.end(), ',', ';');
    const std::string head = d.sequences[f.train].name + "," + tests + ",";
    const auto line = [&](const std::string& det, const std::string& learned,
                          const ExperimentMetrics& m) {
      csv += head + det + "," + learned + "," + csv_num(m.trans) + "," + csv_num(m.rot) + "," +
             csv_num(m.ate) + "\n";
    };
    if (f.bfar) line("bfar", cell_csv(a, d.grid->points()[*f.bfar]), f.bfar_test);
    if (f.cfar)
      line("cfar", "N=" + std::to_string(2 * f.cfar->train) + " Pfa=" + number_text(f.cfar->pfa),
           f.cfar_test);
    line("kstrongest", a.kstrongest_run().label, f.kstrongest_test);
    if (const auto p = a.paper_cell())
      line("bfar-paper", cell_csv(a, d.grid->points()[*p]), f.paper_test);
  }
  return csv;
}

}  // namespace

void write_experiments_csvs(const ExperimentsAnalysis& a, const fs::path& out) {
  const ExperimentsData& d = a.data();
  const std::vector<std::size_t>& all = a.all();
  std::string surface = "a,pfa_ub_paper,b,trans_err_pct,rot_err_deg_per_100m,ate_m\n";
  for (const auto& c : a.cells(all))
    surface += number_text(c.point.a) + "," + number_text(a.pfa_ub(c.point.a)) + "," +
               number_text(c.point.b) + "," + csv_num(c.trans_err_pct) + "," +
               csv_num(c.rot_err_deg_per_100m) + "," + csv_num(c.ate_m) + "\n";
  io::write_text_atomically(out / "error_surface.csv", surface);

  std::string cfar_csv =
      "train_per_side,cells,pfa,scale_a,sequence,trans_err_pct,rot_err_deg_per_100m,ate_m,"
      "frames,detections_per_scan,hz\n";
  std::string comparison =
      "detector,parameters,sequence,trans_err_pct,rot_err_deg_per_100m,ate_m,frames,"
      "detections_per_scan,hz\n";
  for (const auto& r : d.runs) {
    const auto& row = r.row;
    const std::string metrics = csv_num(row.trans_err_pct) + "," +
                                csv_num(row.rot_err_deg_per_100m) + "," + csv_num(row.ate_m) +
                                "," + std::to_string(row.frames) + "," +
                                number_text(row.detections_per_scan) + "," +
                                number_text(row.hz) + "\n";
    const std::string& seq = d.sequences[r.sequence].name;
    if (r.family == "cfar")
      cfar_csv += std::to_string(r.train) + "," + std::to_string(2 * r.train) + "," +
                  number_text(r.pfa) + "," + number_text(r.detector.scale) + "," + seq + "," +
                  metrics;
    else
      comparison += "k-strongest," + r.label + "," + seq + "," + metrics;
  }
  io::write_text_atomically(out / "cfar_vs_pfa.csv", cfar_csv);
  // The comparison: the fixed detectors and each family's best (all sequences).
  const auto add_grid_cell = [&](const std::string& name, std::size_t p) {
    for (std::size_t s : all) {
      const auto& row = d.grid_outcome.rows[p * d.grid->sequences() + s];
      comparison += name + "," + cell_csv(a, d.grid->points()[p]) + "," + d.sequences[s].name +
                    "," + csv_num(row.trans_err_pct) + "," + csv_num(row.rot_err_deg_per_100m) +
                    "," + csv_num(row.ate_m) + "," + std::to_string(row.frames) + "," +
                    number_text(row.detections_per_scan) + "," + number_text(row.hz) + "\n";
    }
  };
  if (const auto p = a.paper_cell()) add_grid_cell("bfar-paper", *p);
  const auto all_cells = a.cells(all);
  if (const auto best = eval::best_cell(all_cells, GridMetric::trans))
    add_grid_cell("bfar-best", *best);
  if (const auto c = a.best_cfar(all))
    for (std::size_t s : all)
      for (const auto* row : a.cfar_rows(c->train, c->pfa, {s}))
        comparison += "cfar-best,N=" + std::to_string(2 * c->train) + " Pfa=" +
                      number_text(c->pfa) + "," + d.sequences[s].name + "," +
                      csv_num(row->trans_err_pct) + "," + csv_num(row->rot_err_deg_per_100m) +
                      "," + csv_num(row->ate_m) + "," + std::to_string(row->frames) + "," +
                      number_text(row->detections_per_scan) + "," + number_text(row->hz) + "\n";
  io::write_text_atomically(out / "comparison.csv", comparison);
  io::write_text_atomically(out / "crossval.csv", crossval_csv(a));
}

}  // namespace bfar::cli
