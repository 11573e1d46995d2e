#include "bfar/apps/experiments_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "bfar/eval/grid/summary.hpp"
#include "bfar/eval/plot.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

namespace fs = std::filesystem;
using eval::GridMetric;

constexpr GridMetric kMetrics[] = {GridMetric::trans, GridMetric::rot, GridMetric::ate};

// A drift this large means the odometry lost track (it is ~100 % when the
// estimate stands still); such results say nothing about the detector.
constexpr double kLostTrackPct = 50.0;

std::string num(const std::optional<double>& v, int digits = 3) {
  if (!v || !std::isfinite(*v)) return "–";
  std::ostringstream s;
  s.precision(digits);
  s << *v;
  return s.str();
}

std::string csv_num(const std::optional<double>& v) { return v ? number_text(*v) : ""; }

std::string pfa_text(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, p >= 0.01 ? "%.3g" : "%.2g", p);
  return buffer;
}

struct Metrics {
  std::optional<double> trans, rot, ate;
  std::optional<double> get(GridMetric m) const {
    return m == GridMetric::trans ? trans : m == GridMetric::rot ? rot : ate;
  }
};

// Mean of each metric over `rows`; a missing value in any row empties it.
Metrics mean_of(const std::vector<const eval::GridRow*>& rows) {
  Metrics m;
  if (rows.empty()) return m;
  const auto mean = [&](std::optional<double> eval::GridRow::*f) -> std::optional<double> {
    double sum = 0.0;
    for (const auto* r : rows) {
      if (!(r->*f)) return std::nullopt;
      sum += *(r->*f);
    }
    return sum / static_cast<double>(rows.size());
  };
  m.trans = mean(&eval::GridRow::trans_err_pct);
  m.rot = mean(&eval::GridRow::rot_err_deg_per_100m);
  m.ate = mean(&eval::GridRow::ate_m);
  return m;
}

Metrics metrics_of(const eval::GridCell& c) {
  return {c.trans_err_pct, c.rot_err_deg_per_100m, c.ate_m};
}

bool better(const std::optional<double>& x, const std::optional<double>& best) {
  return x && (!best || *x < *best);
}

class Report {
 public:
  Report(const ExperimentsData& data, fs::path out) : d_(data), out_(std::move(out)) {
    for (std::size_t s = 0; s < d_.sequences.size(); ++s) all_.push_back(s);
    std::vector<double> pfas = d_.config.cfar_pfa;
    std::sort(pfas.begin(), pfas.end());
    pfas_ = pfas;
  }

  ExperimentsSummary write() {
    write_csvs();
    if (d_.config.plots) write_figures();
    ExperimentsSummary summary;
    std::ostringstream md;
    md << header();
    md << fig2_section();
    md << surface_section(summary);
    md << comparison_section();
    md << crossval_section(summary);
    md << findings_section(summary);
    io::write_text_atomically(out_ / "report.md", md.str());
    return summary;
  }

 private:
  // --- lookups ------------------------------------------------------------
  std::vector<const eval::GridRow*> cfar_rows(int train, double pfa,
                                              const std::vector<std::size_t>& seqs) const {
    std::vector<const eval::GridRow*> rows;
    for (std::size_t s : seqs)
      for (const auto& r : d_.runs)
        if (r.family == "cfar" && r.train == train && r.pfa == pfa && r.sequence == s)
          rows.push_back(&r.row);
    return rows;
  }
  Metrics cfar(int train, double pfa, const std::vector<std::size_t>& seqs) const {
    return mean_of(cfar_rows(train, pfa, seqs));
  }
  Metrics kstrongest(const std::vector<std::size_t>& seqs) const {
    std::vector<const eval::GridRow*> rows;
    for (std::size_t s : seqs)
      for (const auto& r : d_.runs)
        if (r.family == "kstrongest" && r.sequence == s) rows.push_back(&r.row);
    return mean_of(rows);
  }
  const ExperimentRun& kstrongest_run() const {
    for (const auto& r : d_.runs)
      if (r.family == "kstrongest") return r;
    throw InputError("experiments: no k-strongest run");
  }
  std::vector<eval::GridCell> cells(const std::vector<std::size_t>& seqs) const {
    return eval::grid_cells(*d_.grid, d_.grid_outcome.rows, seqs);
  }
  struct CfarChoice {
    int train = 0;
    double pfa = 0.0;
  };
  std::optional<CfarChoice> best_cfar(const std::vector<std::size_t>& seqs) const {
    std::optional<CfarChoice> best;
    std::optional<double> best_value;
    for (int t : d_.config.cfar_train)
      for (double p : d_.config.cfar_pfa) {
        const auto v = cfar(t, p, seqs).trans;
        if (better(v, best_value)) {
          best_value = v;
          best = CfarChoice{t, p};
        }
      }
    return best;
  }
  // The paper's learned cell, if the grid has it.
  std::optional<std::size_t> paper_cell() const {
    const auto& points = d_.grid->points();
    for (std::size_t p = 0; p < points.size(); ++p)
      if (points[p].a == 1.0 && points[p].b == 20.0) return p;
    return std::nullopt;
  }
  double pfa_ub(double a) const { return eval::pfa_ub_of(d_.grid->spec(), a); }
  // The same without commas, for CSV fields.
  std::string cell_csv(const eval::GridPoint& p) const {
    return "a=" + number_text(p.a) + " b=" + number_text(p.b) + " pfa_ub=" +
           number_text(pfa_ub(p.a));
  }
  std::string cell_text(const eval::GridPoint& p) const {
    return "a = " + number_text(p.a) + ", b = " + number_text(p.b) + " (Pfa_ub " +
           pfa_text(pfa_ub(p.a)) + ")";
  }
  std::string names(const std::vector<std::size_t>& seqs) const {
    std::string text;
    for (std::size_t s : seqs) text += (text.empty() ? "" : ", ") + d_.sequences[s].name;
    return text;
  }
  // Runs (grid jobs and the others) on sequence s that lost track, of all.
  std::pair<std::size_t, std::size_t> lost_runs(std::size_t s) const {
    std::size_t lost = 0, runs = 0;
    const auto count = [&](const eval::GridRow& r) {
      ++runs;
      lost += !r.trans_err_pct || *r.trans_err_pct >= kLostTrackPct ? 1 : 0;
    };
    for (std::size_t p = 0; p < d_.grid->points().size(); ++p)
      count(d_.grid_outcome.rows[p * d_.grid->sequences() + s]);
    for (const auto& r : d_.runs)
      if (r.sequence == s) count(r.row);
    return {lost, runs};
  }
  // Sequences on which no detector kept track: reported, not hidden.
  bool lost_by_all(std::size_t s) const {
    std::optional<double> best;
    for (const auto& c : cells({s}))
      if (better(c.trans_err_pct, best)) best = c.trans_err_pct;
    for (const auto& r : d_.runs)
      if (r.sequence == s && better(r.row.trans_err_pct, best)) best = r.row.trans_err_pct;
    return !best || *best >= kLostTrackPct;
  }

  // --- CSV ------------------------------------------------------------------
  void write_csvs() const {
    std::string surface = "a,pfa_ub_paper,b,trans_err_pct,rot_err_deg_per_100m,ate_m\n";
    for (const auto& c : cells(all_))
      surface += number_text(c.point.a) + "," + number_text(pfa_ub(c.point.a)) + "," +
                 number_text(c.point.b) + "," + csv_num(c.trans_err_pct) + "," +
                 csv_num(c.rot_err_deg_per_100m) + "," + csv_num(c.ate_m) + "\n";
    io::write_text_atomically(out_ / "error_surface.csv", surface);

    std::string cfar_csv =
        "train_per_side,cells,pfa,scale_a,sequence,trans_err_pct,rot_err_deg_per_100m,ate_m,"
        "frames,detections_per_scan,hz\n";
    std::string comparison =
        "detector,parameters,sequence,trans_err_pct,rot_err_deg_per_100m,ate_m,frames,"
        "detections_per_scan,hz\n";
    for (const auto& r : d_.runs) {
      const auto& row = r.row;
      const std::string metrics = csv_num(row.trans_err_pct) + "," +
                                  csv_num(row.rot_err_deg_per_100m) + "," + csv_num(row.ate_m) +
                                  "," + std::to_string(row.frames) + "," +
                                  number_text(row.detections_per_scan) + "," +
                                  number_text(row.hz) + "\n";
      const std::string& seq = d_.sequences[r.sequence].name;
      if (r.family == "cfar")
        cfar_csv += std::to_string(r.train) + "," + std::to_string(2 * r.train) + "," +
                    number_text(r.pfa) + "," + number_text(r.detector.scale) + "," + seq + "," +
                    metrics;
      else
        comparison += "k-strongest," + r.label + "," + seq + "," + metrics;
    }
    io::write_text_atomically(out_ / "cfar_vs_pfa.csv", cfar_csv);
    // The comparison: the fixed detectors and each family's best (all sequences).
    const auto add_grid_cell = [&](const std::string& name, std::size_t p) {
      for (std::size_t s : all_) {
        const auto& row = d_.grid_outcome.rows[p * d_.grid->sequences() + s];
        comparison += name + "," + cell_csv(d_.grid->points()[p]) + "," +
                      d_.sequences[s].name + "," + csv_num(row.trans_err_pct) + "," +
                      csv_num(row.rot_err_deg_per_100m) + "," + csv_num(row.ate_m) + "," +
                      std::to_string(row.frames) + "," + number_text(row.detections_per_scan) +
                      "," + number_text(row.hz) + "\n";
      }
    };
    if (const auto p = paper_cell()) add_grid_cell("bfar-paper", *p);
    const auto all_cells = cells(all_);
    if (const auto best = eval::best_cell(all_cells, GridMetric::trans))
      add_grid_cell("bfar-best", *best);
    if (const auto c = best_cfar(all_))
      for (std::size_t s : all_)
        for (const auto* row : cfar_rows(c->train, c->pfa, {s}))
          comparison += "cfar-best,N=" + std::to_string(2 * c->train) + " Pfa=" +
                        number_text(c->pfa) + "," + d_.sequences[s].name + "," +
                        csv_num(row->trans_err_pct) + "," + csv_num(row->rot_err_deg_per_100m) +
                        "," + csv_num(row->ate_m) + "," + std::to_string(row->frames) + "," +
                        number_text(row->detections_per_scan) + "," + number_text(row->hz) +
                        "\n";
    io::write_text_atomically(out_ / "comparison.csv", comparison);
    io::write_text_atomically(out_ / "crossval.csv", crossval_csv());
  }

  // --- figures --------------------------------------------------------------
  static bool all_positive(const std::vector<eval::NamedValues>& lines) {
    for (const auto& l : lines)
      for (double v : l.y)
        if (std::isfinite(v) && v <= 0.0) return false;
    return true;
  }

  void write_figures() const {
    const std::string n = std::to_string(d_.sequences.size());
    {
      std::vector<eval::NamedValues> lines;
      for (int t : d_.config.cfar_train) {
        eval::NamedValues l{"CA-CFAR, N = " + std::to_string(2 * t) + " (" + std::to_string(t) +
                                " + 2 guard per side)",
                            {}};
        for (double p : pfas_)
          l.y.push_back(cfar(t, p, all_).trans.value_or(std::nan("")));
        lines.push_back(std::move(l));
      }
      eval::plot_lines(out_ / "fig2_cfar_vs_pfa.png", pfas_, lines,
                       {"CA-CFAR odometry error vs Pfa (power domain, mean of " + n +
                            " sequences)",
                        "Pfa (design false-alarm probability)", "translation drift [%]"},
                       true, all_positive(lines));
    }
    const auto all_cells = cells(all_);
    eval::GridHeatmapOptions h;
    h.axis = eval::GridAxis::pfa_ub;
    h.title = "BFAR translation drift [%] over Pfa_ub x b (mean of " + n + " sequences)";
    eval::plot_grid_heatmap(out_ / "error_surface.png", d_.grid->spec(), all_cells,
                            GridMetric::trans, h);
    // Metrics vs Pfa_ub, one line per b; x ascending = a descending.
    std::vector<std::size_t> a_order(d_.config.a.size());
    for (std::size_t i = 0; i < a_order.size(); ++i) a_order[i] = i;
    std::sort(a_order.begin(), a_order.end(),
              [&](std::size_t x, std::size_t y) { return d_.config.a[x] > d_.config.a[y]; });
    std::vector<double> x;
    for (std::size_t i : a_order) x.push_back(pfa_ub(d_.config.a[i]));
    const std::size_t nb = d_.config.b.size();
    for (GridMetric m : kMetrics) {
      std::vector<eval::NamedValues> lines;
      for (std::size_t ib = 0; ib < nb; ++ib) {
        eval::NamedValues l{"b = " + number_text(d_.config.b[ib]), {}};
        for (std::size_t ia : a_order)
          l.y.push_back(metrics_of(all_cells[ia * nb + ib]).get(m).value_or(std::nan("")));
        lines.push_back(std::move(l));
      }
      eval::plot_lines(out_ / ("metrics_vs_pfa_ub_" + std::string(eval::to_string(m)) + ".png"),
                       x, lines,
                       {"BFAR " + eval::metric_label(m) + " vs Pfa_ub (mean of " + n +
                            " sequences)",
                        eval::axis_label(d_.grid->spec(), true), eval::metric_label(m)},
                       true, all_positive(lines));
    }
  }

  // --- Markdown -------------------------------------------------------------
  std::string header() const {
    std::ostringstream md;
    const auto& c = d_.config;
    md << "# bfar experiments\n\n"
       << "The experiments of the BFAR paper (§IV) on " << d_.sequences.size()
       << " sequence(s), with CFEAR-style odometry (preset `" << c.preset << "`).\n\n"
       << "| sequence | scans used | of | ground-truth path |\n|---|---|---|---|\n";
    for (std::size_t s : all_) {
      const auto& seq = d_.sequences[s];
      double length = 0.0;
      for (std::size_t i = 1; i < seq.frames; ++i) {
        const auto& p0 = seq.sequence->absolute_pose(i - 1);
        const auto& p1 = seq.sequence->absolute_pose(i);
        if (p0 && p1) length += std::hypot(p1->x - p0->x, p1->y - p0->y);
      }
      md << "| " << seq.name << " | " << seq.frames << " | " << seq.sequence->size() << " | "
         << num(length, 4) << " m |\n";
    }
    std::string lengths;
    for (double l : c.evaluation.drift.lengths_m)
      lengths += (lengths.empty() ? "" : ", ") + number_text(l);
    md << "\nMetrics: KITTI drift over segments of " << lengths << " m starting every "
       << c.evaluation.drift.step
       << " frames (translation %, rotation °/100 m) and ATE (RMSE after SE(2) alignment, m). "
          "Across sequences: the **mean of sequences** (each weighted equally). A drift of "
          "about 100 % means the odometry lost track (the estimate stood still).\n\n"
       << "Detectors: BFAR `T = a·Z + b`, CA over 10 training + 2 guard cells per side (N = 20) "
          "on the amplitude `10^(x/40)` (the authors' implementation), `a` on the window mean, Pfa_ub in the paper's convention "
          "(1 + a)^-20 (see README, *Threshold math*); CA-CFAR `T = a·Z` in the power domain "
          "(exact Pfa for exponential speckle) with 2 guard cells per side; k-strongest with "
       << kstrongest_run().label << " (the preset's CFEAR filter).\n\n"
       << "Runs: " << d_.grid->jobs() << " BFAR grid jobs (" << d_.grid_outcome.jobs_run
       << " computed now, " << d_.grid_outcome.jobs_total - d_.grid_outcome.jobs_run
       << " reused from grid.csv) and " << d_.runs.size() << " other runs on " << d_.threads
       << " worker(s), " << num(d_.wall_s, 4) << " s.\n\n";
    if (!c.plots) md << "Figures were not drawn (`--no-plot`); the links below are empty.\n\n";
    return md.str();
  }

  std::string fig2_section() const {
    std::ostringstream md;
    md << "## CA-CFAR: odometry error vs Pfa (the paper's Fig. 2)\n\n"
       << "![CA-CFAR vs Pfa](fig2_cfar_vs_pfa.png)\n\n"
       << "Translation drift [%], mean of sequences (data: `cfar_vs_pfa.csv`):\n\n| Pfa |";
    for (int t : d_.config.cfar_train) md << " N = " << 2 * t << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < d_.config.cfar_train.size(); ++i) md << "---|";
    md << "\n";
    for (double p : pfas_) {
      md << "| " << pfa_text(p) << " |";
      for (int t : d_.config.cfar_train) md << " " << num(cfar(t, p, all_).trans) << " |";
      md << "\n";
    }
    return md.str() + "\n";
  }

  std::string surface_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    const auto all_cells = cells(all_);
    const std::size_t nb = d_.config.b.size();
    md << "## BFAR: the error surface over Pfa_ub × b\n\n"
       << "![error surface](error_surface.png)\n\n"
       << "Translation drift [%], mean of sequences (data: `error_surface.csv`, per job "
          "`grid.csv`):\n\n| b \\ a (Pfa_ub) |";
    for (double a : d_.config.a) md << " " << number_text(a) << " (" << pfa_text(pfa_ub(a)) << ") |";
    md << "\n|---|";
    for (std::size_t i = 0; i < d_.config.a.size(); ++i) md << "---|";
    md << "\n";
    const auto best = eval::best_cell(all_cells, GridMetric::trans);
    for (std::size_t ib = 0; ib < nb; ++ib) {
      md << "| " << number_text(d_.config.b[ib]) << " |";
      for (std::size_t ia = 0; ia < d_.config.a.size(); ++ia) {
        const std::size_t p = ia * nb + ib;
        const std::string v = num(all_cells[p].trans_err_pct);
        md << " " << (best && *best == p ? "**" + v + "**" : v) << " |";
      }
      md << "\n";
    }
    md << "\nThe same per metric, one line per b:\n\n"
       << "![drift vs Pfa_ub](metrics_vs_pfa_ub_trans.png)\n"
       << "![rotation vs Pfa_ub](metrics_vs_pfa_ub_rot.png)\n"
       << "![ATE vs Pfa_ub](metrics_vs_pfa_ub_ate.png)\n\n";
    md << "### Learned parameters\n\n";
    if (best) {
      const auto& c = all_cells[*best];
      summary.learned = cell_text(c.point);
      md << "On all sequences together: **" << cell_text(c.point) << "**, translation drift "
         << num(c.trans_err_pct) << " %, rotation " << num(c.rot_err_deg_per_100m)
         << " °/100 m, ATE " << num(c.ate_m) << " m (the paper learned a = 1, b = 20, Pfa_ub "
         << "9.5e-7, on Oxford).\n\n| learned on | (a, b) | drift % | °/100 m | ATE m |\n"
         << "|---|---|---|---|---|\n";
      for (std::size_t s : all_) {
        const auto cs = cells({s});
        if (const auto b = eval::best_cell(cs, GridMetric::trans))
          md << "| " << d_.sequences[s].name << " | " << cell_text(cs[*b].point) << " | "
             << num(cs[*b].trans_err_pct) << " | " << num(cs[*b].rot_err_deg_per_100m) << " | "
             << num(cs[*b].ate_m) << " |\n";
      }
      md << "\n";
    } else {
      summary.learned = "none (no cell has a drift value)";
      md << "No cell has a drift value (sequences too short for the segment lengths?).\n\n";
    }
    return md.str();
  }

  std::string comparison_section() const {
    std::ostringstream md;
    md << "## Detectors compared (data: `comparison.csv`)\n\n"
       << "`best` rows are learned on all sequences (optimistic); the cross-validation below "
          "is the fair comparison.\n\n| detector | parameters |";
    for (std::size_t s : all_) md << " " << d_.sequences[s].name << " |";
    md << " mean drift % | mean °/100 m | mean ATE m |\n|---|---|";
    for (std::size_t i = 0; i < all_.size(); ++i) md << "---|";
    md << "---|---|---|\n";
    const auto row = [&](const std::string& name, const std::string& params,
                         const std::function<Metrics(const std::vector<std::size_t>&)>& f) {
      md << "| " << name << " | " << params << " |";
      for (std::size_t s : all_) md << " " << num(f({s}).trans) << " |";
      const Metrics m = f(all_);
      md << " " << num(m.trans) << " | " << num(m.rot) << " | " << num(m.ate) << " |\n";
    };
    const auto grid_metrics = [&](std::size_t p) {
      return [this, p](const std::vector<std::size_t>& seqs) {
        return metrics_of(cells(seqs)[p]);
      };
    };
    if (const auto p = paper_cell())
      row("BFAR (paper)", cell_text(d_.grid->points()[*p]), grid_metrics(*p));
    if (const auto b = eval::best_cell(cells(all_), GridMetric::trans))
      row("BFAR (best)", cell_text(d_.grid->points()[*b]), grid_metrics(*b));
    if (const auto c = best_cfar(all_))
      row("CA-CFAR (best)", "N = " + std::to_string(2 * c->train) + ", Pfa = " + pfa_text(c->pfa),
          [this, c](const std::vector<std::size_t>& seqs) { return cfar(c->train, c->pfa, seqs); });
    row("k-strongest", kstrongest_run().label,
        [this](const std::vector<std::size_t>& seqs) { return kstrongest(seqs); });
    md << "\nRuns that lost track (drift ≥ " << kLostTrackPct << " %), per sequence:";
    for (std::size_t s : all_) {
      const auto [lost, runs] = lost_runs(s);
      md << (s == 0 ? " " : ", ") << d_.sequences[s].name << " " << lost << " of " << runs;
    }
    md << ".\n";
    for (std::size_t s : all_)
      if (lost_by_all(s))
        md << "\nOn **" << d_.sequences[s].name << "** every detector's drift is ≥ "
           << kLostTrackPct
           << " %: the odometry lost track whatever the detector, so that sequence says "
              "nothing about detection.\n";
    return md.str() + "\n";
  }

  struct Fold {
    std::size_t train = 0;
    std::vector<std::size_t> test;
    std::optional<std::size_t> bfar;  // learned cell
    std::optional<CfarChoice> cfar;
    Metrics bfar_test, cfar_test, kstrongest_test, paper_test;
  };

  std::vector<Fold> folds() const {
    std::vector<Fold> out;
    if (all_.size() < 2) return out;
    const auto paper = paper_cell();
    for (std::size_t s : all_) {
      Fold f;
      f.train = s;
      for (std::size_t t : all_)
        if (t != s) f.test.push_back(t);
      f.bfar = eval::best_cell(cells({s}), GridMetric::trans);
      if (f.bfar) f.bfar_test = metrics_of(cells(f.test)[*f.bfar]);
      f.cfar = best_cfar({s});
      if (f.cfar) f.cfar_test = cfar(f.cfar->train, f.cfar->pfa, f.test);
      f.kstrongest_test = kstrongest(f.test);
      if (paper) f.paper_test = metrics_of(cells(f.test)[*paper]);
      out.push_back(std::move(f));
    }
    return out;
  }

  std::string crossval_csv() const {
    std::string csv =
        "train_sequence,test_sequences,detector,learned,trans_err_pct,rot_err_deg_per_100m,"
        "ate_m\n";
    for (const Fold& f : folds()) {
      std::string tests = names(f.test);
      std::replace(tests.begin(), tests.end(), ',', ';');
      const std::string head = d_.sequences[f.train].name + "," + tests + ",";
      const auto line = [&](const std::string& det, const std::string& learned, const Metrics& m) {
        csv += head + det + "," + learned + "," + csv_num(m.trans) + "," + csv_num(m.rot) + "," +
               csv_num(m.ate) + "\n";
      };
      if (f.bfar) line("bfar", cell_csv(d_.grid->points()[*f.bfar]), f.bfar_test);
      if (f.cfar)
        line("cfar", "N=" + std::to_string(2 * f.cfar->train) + " Pfa=" + number_text(f.cfar->pfa),
             f.cfar_test);
      line("kstrongest", kstrongest_run().label, f.kstrongest_test);
      if (const auto p = paper_cell()) line("bfar-paper", cell_csv(d_.grid->points()[*p]), f.paper_test);
    }
    return csv;
  }

  // Mean over folds of a test metric (nullopt if any fold lacks it).
  template <class Get>
  static std::optional<double> fold_mean(const std::vector<Fold>& fs, Get get) {
    if (fs.empty()) return std::nullopt;
    double sum = 0.0;
    for (const Fold& f : fs) {
      const auto v = get(f);
      if (!v) return std::nullopt;
      sum += *v;
    }
    return sum / static_cast<double>(fs.size());
  }

  std::string crossval_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    md << "## Cross-validation: learn on one sequence, test on the others (data: "
          "`crossval.csv`)\n\n";
    const auto fs = folds();
    if (fs.empty()) {
      md << "Needs at least two sequences.\n\n";
      summary.crossval = "cross-validation needs at least two sequences";
      return md.str();
    }
    md << "Each detector's parameters are learned (smallest translation drift) on the training "
          "sequence alone and tested on the others; test values are means over the test "
          "sequences. k-strongest and BFAR (paper) are fixed.\n\n"
       << "| train on | BFAR learned | test drift % | °/100 m | ATE m | CA-CFAR learned | test "
          "drift % | k-strongest test drift % | BFAR (paper) test drift % |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const Fold& f : fs) {
      md << "| " << d_.sequences[f.train].name << " | "
         << (f.bfar ? cell_text(d_.grid->points()[*f.bfar]) : "–") << " | "
         << num(f.bfar_test.trans) << " | " << num(f.bfar_test.rot) << " | "
         << num(f.bfar_test.ate) << " | "
         << (f.cfar ? "N = " + std::to_string(2 * f.cfar->train) + ", Pfa " +
                          pfa_text(f.cfar->pfa)
                    : "–")
         << " | " << num(f.cfar_test.trans) << " | " << num(f.kstrongest_test.trans) << " | "
         << num(f.paper_test.trans) << " |\n";
    }
    const auto bfar = fold_mean(fs, [](const Fold& f) { return f.bfar_test.trans; });
    const auto cfar_m = fold_mean(fs, [](const Fold& f) { return f.cfar_test.trans; });
    const auto ks = fold_mean(fs, [](const Fold& f) { return f.kstrongest_test.trans; });
    const auto paper = fold_mean(fs, [](const Fold& f) { return f.paper_test.trans; });
    md << "| **mean over folds** | | **" << num(bfar) << "** | | | | **" << num(cfar_m)
       << "** | **" << num(ks) << "** | **" << num(paper) << "** |\n\n";
    summary.crossval = "test drift % (mean over folds): BFAR learned " + num(bfar) +
                       ", CA-CFAR learned " + num(cfar_m) + ", k-strongest " + num(ks) +
                       ", BFAR paper " + num(paper);
    return md.str();
  }

  // Fraction of `values` within 1.5x of their minimum (missing values count
  // as not near); nullopt when the minimum means lost track.
  static std::optional<double> near_best(const std::vector<std::optional<double>>& values) {
    std::optional<double> lo;
    for (const auto& v : values)
      if (better(v, lo)) lo = v;
    if (!lo || *lo >= kLostTrackPct || values.empty()) return std::nullopt;
    std::size_t near = 0;
    for (const auto& v : values) near += v && *v <= 1.5 * *lo ? 1 : 0;
    return static_cast<double>(near) / static_cast<double>(values.size());
  }

  // Per sequence, at the family's best window / offset on that sequence: the
  // fraction of the tested Pfa (CA-CFAR) or Pfa_ub (BFAR) values within 1.5x
  // of the best drift; averaged over the sequences where the family keeps track.
  std::pair<std::optional<double>, std::size_t> cfar_robustness() const {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t s : all_) {
      const auto c = best_cfar({s});
      if (!c) continue;
      std::vector<std::optional<double>> values;
      for (double p : pfas_) values.push_back(cfar(c->train, p, {s}).trans);
      if (const auto f = near_best(values)) {
        sum += *f;
        ++n;
      }
    }
    return {n ? std::optional(sum / static_cast<double>(n)) : std::nullopt, n};
  }
  std::pair<std::optional<double>, std::size_t> bfar_robustness() const {
    double sum = 0.0;
    std::size_t n = 0;
    const std::size_t nb = d_.config.b.size();
    for (std::size_t s : all_) {
      const auto cs = cells({s});
      const auto b = eval::best_cell(cs, GridMetric::trans);
      if (!b) continue;
      std::vector<std::optional<double>> values;
      for (std::size_t ia = 0; ia < d_.config.a.size(); ++ia)
        values.push_back(cs[ia * nb + *b % nb].trans_err_pct);
      if (const auto f = near_best(values)) {
        sum += *f;
        ++n;
      }
    }
    return {n ? std::optional(sum / static_cast<double>(n)) : std::nullopt, n};
  }

  std::string findings_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    md << "## The paper's findings, checked\n\n";
    std::string lines;
    // 1. BFAR >= k-strongest, on the cross-validated test drift.
    const auto fs = folds();
    const auto bfar = fold_mean(fs, [](const Fold& f) { return f.bfar_test.trans; });
    const auto ks = fold_mean(fs, [](const Fold& f) { return f.kstrongest_test.trans; });
    if (bfar && ks) {
      std::size_t wins = 0, pairs = 0;
      for (const Fold& f : fs)
        for (std::size_t t : f.test) {
          const auto kb = kstrongest({t}).trans;
          const auto bb = f.bfar ? metrics_of(cells({t})[*f.bfar]).trans : std::nullopt;
          if (!kb || !bb) continue;
          ++pairs;
          wins += *bb <= *kb ? 1 : 0;
        }
      const bool ok = *bfar <= *ks;
      const std::string l = std::string(ok ? "reproduced" : "NOT reproduced") +
                            ": mean test drift over folds, BFAR (learned) " + num(bfar) +
                            " % vs k-strongest " + num(ks) + " %; BFAR at least as good on " +
                            std::to_string(wins) + " of " + std::to_string(pairs) +
                            " (fold, test sequence) pairs";
      md << "1. *BFAR is at least as good as k-strongest*: **" << l << "**.\n";
      lines += l + "\n";
    } else {
      md << "1. *BFAR vs k-strongest*: not decided (needs two sequences with drift values).\n";
    }
    // 2. CA-CFAR sensitive to Pfa; BFAR robust across Pfa_ub.
    const auto [cfar_near, cfar_n] = cfar_robustness();
    const auto [bfar_near, bfar_n] = bfar_robustness();
    if (cfar_near && bfar_near) {
      const bool ok = *bfar_near > *cfar_near;
      const std::string l =
          std::string(ok ? "reproduced" : "NOT reproduced") + ": within 1.5x of the best drift " +
          "lie " + num(100 * *bfar_near, 3) + " % of the Pfa_ub values for BFAR (" +
          std::to_string(bfar_n) + " sequence(s)) and " + num(100 * *cfar_near, 3) +
          " % of the Pfa values for CA-CFAR (" + std::to_string(cfar_n) + " sequence(s))";
      md << "2. *CA-CFAR is sensitive to Pfa, BFAR robust across Pfa_ub*: per sequence, at each "
            "detector's best window (CA-CFAR) or offset b (BFAR) on it, the share of the tested "
            "Pfa (" << pfa_text(pfas_.front()) << " to " << pfa_text(pfas_.back())
         << ") or Pfa_ub values whose drift is within 1.5x of the best, averaged over the "
            "sequences where the detector keeps track (drift < "
         << kLostTrackPct << " % somewhere): **" << l << "**.\n";
      lines += l + "\n";
    } else {
      md << "2. *CA-CFAR vs BFAR sensitivity*: not decided (a detector never kept track).\n";
    }
    md << "\nThese are simulated sequences (`bfar simulate`); the paper's numbers are Oxford "
          "Radar RobotCar. What carries over is the shape of the curves, not the values.\n";
    summary.findings = lines;
    return md.str();
  }

  const ExperimentsData& d_;
  fs::path out_;
  std::vector<std::size_t> all_;
  std::vector<double> pfas_;
};

}  // namespace

ExperimentsSummary write_experiments_report(const ExperimentsData& data, const fs::path& out) {
  return Report(data, out).write();
}

}  // namespace bfar::cli
