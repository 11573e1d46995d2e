// `bfar experiments`: the numbers of the report, computed from the finished
// runs (experiments_plan.hpp) and rendered by experiments_render.hpp.
//
// Metrics are means over sequences (each sequence weighted equally; a
// missing value in any of them leaves the mean missing). Learning picks the
// smallest mean translation drift (ties: the first in grid / list order).
// Cross-validation: per fold, learn on one sequence, test on the others.
// A drift of kLostTrackPct or more means the odometry lost track.
//
// Errors: InputError when the data has no k-strongest run.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bfar/apps/experiments_plan.hpp"
#include "bfar/eval/grid/summary.hpp"

namespace bfar::cli {

// A drift this large means the odometry lost track (it is ~100 % when the
// estimate stands still); such results say nothing about the detector.
inline constexpr double kLostTrackPct = 50.0;

struct ExperimentMetrics {
  std::optional<double> trans, rot, ate;
  std::optional<double> get(eval::GridMetric m) const {
    return m == eval::GridMetric::trans ? trans : m == eval::GridMetric::rot ? rot : ate;
  }
};

ExperimentMetrics metrics_of(const eval::GridCell& c);

/// Whether `x` exists and beats `best` (which may be missing).
bool better(const std::optional<double>& x, const std::optional<double>& best);

/// A CA-CFAR window and Pfa.
struct CfarChoice {
  int train = 0;
  double pfa = 0.0;
};

/// One cross-validation fold: learned on `train`, tested on `test`.
struct Fold {
  std::size_t train = 0;
  std::vector<std::size_t> test;
  std::optional<std::size_t> bfar;  ///< the learned grid cell
  std::optional<CfarChoice> cfar;
  ExperimentMetrics bfar_test, cfar_test, kstrongest_test, paper_test;
};

/// Of a family: the mean over sequences of the share of its tested Pfa (or
/// Pfa_ub) values within 1.5x of its best drift, and over how many sequences.
struct Robustness {
  std::optional<double> near_best;
  std::size_t sequences = 0;
};

/// BFAR (learned, per fold) against k-strongest on each (fold, test sequence).
struct PairwiseWins {
  std::size_t wins = 0;   ///< BFAR's drift at most k-strongest's
  std::size_t pairs = 0;  ///< pairs where both have a drift
};

class ExperimentsAnalysis {
 public:
  explicit ExperimentsAnalysis(const ExperimentsData& data);

  const ExperimentsData& data() const { return d_; }
  /// Every sequence index, in order.
  const std::vector<std::size_t>& all() const { return all_; }
  /// The CA-CFAR Pfa values, ascending.
  const std::vector<double>& pfas() const { return pfas_; }

  std::vector<const eval::GridRow*> cfar_rows(int train, double pfa,
                                              const std::vector<std::size_t>& seqs) const;
  ExperimentMetrics cfar(int train, double pfa, const std::vector<std::size_t>& seqs) const;
  ExperimentMetrics kstrongest(const std::vector<std::size_t>& seqs) const;
  /// The first k-strongest run (its label names the parameters).
  const ExperimentRun& kstrongest_run() const;
  /// The grid's cells with their metrics over `seqs`, in grid order.
  std::vector<eval::GridCell> cells(const std::vector<std::size_t>& seqs) const;
  /// The CA-CFAR window and Pfa of the smallest mean drift over `seqs`.
  std::optional<CfarChoice> best_cfar(const std::vector<std::size_t>& seqs) const;
  /// The paper's learned cell (a = 1, b = 20), if the grid has it.
  std::optional<std::size_t> paper_cell() const;
  /// Pfa_ub of scale `a` in the grid's convention.
  double pfa_ub(double a) const;
  /// Runs (grid jobs and the others) on sequence s that lost track, of all.
  std::pair<std::size_t, std::size_t> lost_runs(std::size_t s) const;
  /// Whether no detector kept track on sequence s.
  bool lost_by_all(std::size_t s) const;
  /// The cross-validation folds; none with fewer than two sequences.
  std::vector<Fold> folds() const;
  PairwiseWins bfar_vs_kstrongest(const std::vector<Fold>& folds) const;
  /// Per sequence at CA-CFAR's best window there, over the tested Pfa.
  Robustness cfar_robustness() const;
  /// Per sequence at BFAR's best offset b there, over the tested a (Pfa_ub).
  Robustness bfar_robustness() const;

 private:
  const ExperimentsData& d_;
  std::vector<std::size_t> all_;
  std::vector<double> pfas_;
};

/// Mean over folds of a test metric (nullopt if any fold lacks it, or none).
template <class Get>
std::optional<double> fold_mean(const std::vector<Fold>& folds, Get get) {
  if (folds.empty()) return std::nullopt;
  double sum = 0.0;
  for (const Fold& f : folds) {
    const auto v = get(f);
    if (!v) return std::nullopt;
    sum += *v;
  }
  return sum / static_cast<double>(folds.size());
}

}  // namespace bfar::cli
