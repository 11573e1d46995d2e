// report.md of `bfar experiments` (experiments_report.hpp): the sections in
// order, each a table or a statement over the analysis' numbers.
#include <cmath>
#include <functional>
#include <sstream>

#include "bfar/apps/experiments_render.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

using eval::GridMetric;

class Markdown {
 public:
  explicit Markdown(const ExperimentsAnalysis& analysis) : a_(analysis), d_(analysis.data()) {}

  std::string write(ExperimentsSummary& summary) const {
    std::ostringstream md;
    md << header();
    md << fig2_section();
    md << surface_section(summary);
    md << comparison_section();
    md << crossval_section(summary);
    md << findings_section(summary);
    return md.str();
  }

 private:
  std::string header() const {
    std::ostringstream md;
    const auto& c = d_.config;
    md << "# bfar experiments\n\n"
       << "The experiments of the BFAR paper (§IV) on " << d_.sequences.size()
       << " sequence(s), with CFEAR-style odometry (preset `" << c.preset << "`).\n\n"
       << "| sequence | scans used | of | ground-truth path |\n|---|---|---|---|\n";
    for (std::size_t s : a_.all()) {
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
       << a_.kstrongest_run().label << " (the preset's CFEAR filter).\n\n"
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
    for (double p : a_.pfas()) {
      md << "| " << pfa_text(p) << " |";
      for (int t : d_.config.cfar_train) md << " " << num(a_.cfar(t, p, a_.all()).trans) << " |";
      md << "\n";
    }
    return md.str() + "\n";
  }

  std::string surface_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    const auto all_cells = a_.cells(a_.all());
    const std::size_t nb = d_.config.b.size();
    md << "## BFAR: the error surface over Pfa_ub × b\n\n"
       << "![error surface](error_surface.png)\n\n"
       << "Translation drift [%], mean of sequences (data: `error_surface.csv`, per job "
          "`grid.csv`):\n\n| b \\ a (Pfa_ub) |";
    for (double a : d_.config.a) md << " " << number_text(a) << " (" << pfa_text(a_.pfa_ub(a)) << ") |";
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
      summary.learned = cell_text(a_, c.point);
      md << "On all sequences together: **" << cell_text(a_, c.point) << "**, translation drift "
         << num(c.trans_err_pct) << " %, rotation " << num(c.rot_err_deg_per_100m)
         << " °/100 m, ATE " << num(c.ate_m) << " m (the paper learned a = 1, b = 20, Pfa_ub "
         << "9.5e-7, on Oxford).\n\n| learned on | (a, b) | drift % | °/100 m | ATE m |\n"
         << "|---|---|---|---|---|\n";
      for (std::size_t s : a_.all()) {
        const auto cs = a_.cells({s});
        if (const auto b = eval::best_cell(cs, GridMetric::trans))
          md << "| " << d_.sequences[s].name << " | " << cell_text(a_, cs[*b].point) << " | "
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
    for (std::size_t s : a_.all()) md << " " << d_.sequences[s].name << " |";
    md << " mean drift % | mean °/100 m | mean ATE m |\n|---|---|";
    for (std::size_t i = 0; i < a_.all().size(); ++i) md << "---|";
    md << "---|---|---|\n";
    const auto row = [&](const std::string& name, const std::string& params,
                         const std::function<ExperimentMetrics(const std::vector<std::size_t>&)>& f) {
      md << "| " << name << " | " << params << " |";
      for (std::size_t s : a_.all()) md << " " << num(f({s}).trans) << " |";
      const ExperimentMetrics m = f(a_.all());
      md << " " << num(m.trans) << " | " << num(m.rot) << " | " << num(m.ate) << " |\n";
    };
    const auto grid_metrics = [&](std::size_t p) {
      return [this, p](const std::vector<std::size_t>& seqs) {
        return metrics_of(a_.cells(seqs)[p]);
      };
    };
    if (const auto p = a_.paper_cell())
      row("BFAR (paper)", cell_text(a_, d_.grid->points()[*p]), grid_metrics(*p));
    if (const auto b = eval::best_cell(a_.cells(a_.all()), GridMetric::trans))
      row("BFAR (best)", cell_text(a_, d_.grid->points()[*b]), grid_metrics(*b));
    if (const auto c = a_.best_cfar(a_.all()))
      row("CA-CFAR (best)", "N = " + std::to_string(2 * c->train) + ", Pfa = " + pfa_text(c->pfa),
          [this, c](const std::vector<std::size_t>& seqs) { return a_.cfar(c->train, c->pfa, seqs); });
    row("k-strongest", a_.kstrongest_run().label,
        [this](const std::vector<std::size_t>& seqs) { return a_.kstrongest(seqs); });
    md << "\nRuns that lost track (drift ≥ " << kLostTrackPct << " %), per sequence:";
    for (std::size_t s : a_.all()) {
      const auto [lost, runs] = a_.lost_runs(s);
      md << (s == 0 ? " " : ", ") << d_.sequences[s].name << " " << lost << " of " << runs;
    }
    md << ".\n";
    for (std::size_t s : a_.all())
      if (a_.lost_by_all(s))
        md << "\nOn **" << d_.sequences[s].name << "** every detector's drift is ≥ "
           << kLostTrackPct
           << " %: the odometry lost track whatever the detector, so that sequence says "
              "nothing about detection.\n";
    return md.str() + "\n";
  }

  std::string crossval_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    md << "## Cross-validation: learn on one sequence, test on the others (data: "
          "`crossval.csv`)\n\n";
    const auto fs = a_.folds();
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
         << (f.bfar ? cell_text(a_, d_.grid->points()[*f.bfar]) : "–") << " | "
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

  std::string findings_section(ExperimentsSummary& summary) const {
    std::ostringstream md;
    md << "## The paper's findings, checked\n\n";
    std::string lines;
    // 1. BFAR >= k-strongest, on the cross-validated test drift.
    const auto fs = a_.folds();
    const auto bfar = fold_mean(fs, [](const Fold& f) { return f.bfar_test.trans; });
    const auto ks = fold_mean(fs, [](const Fold& f) { return f.kstrongest_test.trans; });
    if (bfar && ks) {
      const auto [wins, pairs] = a_.bfar_vs_kstrongest(fs);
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
    const auto [cfar_near, cfar_n] = a_.cfar_robustness();
    const auto [bfar_near, bfar_n] = a_.bfar_robustness();
    if (cfar_near && bfar_near) {
      const bool ok = *bfar_near > *cfar_near;
      const std::string l =
          std::string(ok ? "reproduced" : "NOT reproduced") + ": within 1.5x of the best drift " +
          "lie " + num(100 * *bfar_near, 3) + " % of the Pfa_ub values for BFAR (" +
          std::to_string(bfar_n) + " sequence(s)) and " + num(100 * *cfar_near, 3) +
          " % of the Pfa values for CA-CFAR (" + std::to_string(cfar_n) + " sequence(s))";
      md << "2. *CA-CFAR is sensitive to Pfa, BFAR robust across Pfa_ub*: per sequence, at each "
            "detector's best window (CA-CFAR) or offset b (BFAR) on it, the share of the tested "
            "Pfa (" << pfa_text(a_.pfas().front()) << " to " << pfa_text(a_.pfas().back())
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

  const ExperimentsAnalysis& a_;
  const ExperimentsData& d_;
};

}  // namespace

std::string experiments_markdown(const ExperimentsAnalysis& analysis, ExperimentsSummary& summary) {
  return Markdown(analysis).write(summary);
}

}  // namespace bfar::cli
