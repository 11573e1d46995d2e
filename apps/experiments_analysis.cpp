#include "bfar/apps/experiments_analysis.hpp"

#include <algorithm>

#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

using eval::GridMetric;

// Mean of each metric over `rows`; a missing value in any row empties it.
ExperimentMetrics mean_of(const std::vector<const eval::GridRow*>& rows) {
  ExperimentMetrics m;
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

// Fraction of `values` within 1.5x of their minimum (missing values count
// as not near); nullopt when the minimum means lost track.
std::optional<double> near_best(const std::vector<std::optional<double>>& values) {
  std::optional<double> lo;
  for (const auto& v : values)
    if (better(v, lo)) lo = v;
  if (!lo || *lo >= kLostTrackPct || values.empty()) return std::nullopt;
  std::size_t near = 0;
  for (const auto& v : values) near += v && *v <= 1.5 * *lo ? 1 : 0;
  return static_cast<double>(near) / static_cast<double>(values.size());
}

// Averages the per-sequence shares, over the sequences that have one.
class RobustnessSum {
 public:
  void add(const std::vector<std::optional<double>>& values) {
    if (const auto f = near_best(values)) {
      sum_ += *f;
      ++n_;
    }
  }
  Robustness result() const {
    return {n_ ? std::optional(sum_ / static_cast<double>(n_)) : std::nullopt, n_};
  }

 private:
  double sum_ = 0.0;
  std::size_t n_ = 0;
};

}  // namespace

ExperimentMetrics metrics_of(const eval::GridCell& c) {
  return {c.trans_err_pct, c.rot_err_deg_per_100m, c.ate_m};
}

bool better(const std::optional<double>& x, const std::optional<double>& best) {
  return x && (!best || *x < *best);
}

ExperimentsAnalysis::ExperimentsAnalysis(const ExperimentsData& data) : d_(data) {
  for (std::size_t s = 0; s < d_.sequences.size(); ++s) all_.push_back(s);
  std::vector<double> pfas = d_.config.cfar_pfa;
  std::sort(pfas.begin(), pfas.end());
  pfas_ = pfas;
}

std::vector<const eval::GridRow*> ExperimentsAnalysis::cfar_rows(
    int train, double pfa, const std::vector<std::size_t>& seqs) const {
  std::vector<const eval::GridRow*> rows;
  for (std::size_t s : seqs)
    for (const auto& r : d_.runs)
      if (r.family == "cfar" && r.train == train && r.pfa == pfa && r.sequence == s)
        rows.push_back(&r.row);
  return rows;
}

ExperimentMetrics ExperimentsAnalysis::cfar(int train, double pfa,
                                            const std::vector<std::size_t>& seqs) const {
  return mean_of(cfar_rows(train, pfa, seqs));
}

ExperimentMetrics ExperimentsAnalysis::kstrongest(const std::vector<std::size_t>& seqs) const {
  std::vector<const eval::GridRow*> rows;
  for (std::size_t s : seqs)
    for (const auto& r : d_.runs)
      if (r.family == "kstrongest" && r.sequence == s) rows.push_back(&r.row);
  return mean_of(rows);
}

const ExperimentRun& ExperimentsAnalysis::kstrongest_run() const {
  for (const auto& r : d_.runs)
    if (r.family == "kstrongest") return r;
  throw InputError("experiments: no k-strongest run");
}

std::vector<eval::GridCell> ExperimentsAnalysis::cells(const std::vector<std::size_t>& seqs) const {
  return eval::grid_cells(*d_.grid, d_.grid_outcome.rows, seqs);
}

std::optional<CfarChoice> ExperimentsAnalysis::best_cfar(
    const std::vector<std::size_t>& seqs) const {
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

std::optional<std::size_t> ExperimentsAnalysis::paper_cell() const {
  const auto& points = d_.grid->points();
  for (std::size_t p = 0; p < points.size(); ++p)
    if (points[p].a == 1.0 && points[p].b == 20.0) return p;
  return std::nullopt;
}

double ExperimentsAnalysis::pfa_ub(double a) const { return eval::pfa_ub_of(d_.grid->spec(), a); }

std::pair<std::size_t, std::size_t> ExperimentsAnalysis::lost_runs(std::size_t s) const {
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

bool ExperimentsAnalysis::lost_by_all(std::size_t s) const {
  std::optional<double> best;
  for (const auto& c : cells({s}))
    if (better(c.trans_err_pct, best)) best = c.trans_err_pct;
  for (const auto& r : d_.runs)
    if (r.sequence == s && better(r.row.trans_err_pct, best)) best = r.row.trans_err_pct;
  return !best || *best >= kLostTrackPct;
}

std::vector<Fold> ExperimentsAnalysis::folds() const {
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

PairwiseWins ExperimentsAnalysis::bfar_vs_kstrongest(const std::vector<Fold>& folds) const {
  PairwiseWins w;
  for (const Fold& f : folds)
    for (std::size_t t : f.test) {
      const auto kb = kstrongest({t}).trans;
      const auto bb = f.bfar ? metrics_of(cells({t})[*f.bfar]).trans : std::nullopt;
      if (!kb || !bb) continue;
      ++w.pairs;
      w.wins += *bb <= *kb ? 1 : 0;
    }
  return w;
}

Robustness ExperimentsAnalysis::cfar_robustness() const {
  RobustnessSum sum;
  for (std::size_t s : all_) {
    const auto c = best_cfar({s});
    if (!c) continue;
    std::vector<std::optional<double>> values;
    for (double p : pfas_) values.push_back(cfar(c->train, p, {s}).trans);
    sum.add(values);
  }
  return sum.result();
}

Robustness ExperimentsAnalysis::bfar_robustness() const {
  RobustnessSum sum;
  const std::size_t nb = d_.config.b.size();
  for (std::size_t s : all_) {
    const auto cs = cells({s});
    const auto b = eval::best_cell(cs, GridMetric::trans);
    if (!b) continue;
    std::vector<std::optional<double>> values;
    for (std::size_t ia = 0; ia < d_.config.a.size(); ++ia)
      values.push_back(cs[ia * nb + *b % nb].trans_err_pct);
    sum.add(values);
  }
  return sum.result();
}

}  // namespace bfar::cli
