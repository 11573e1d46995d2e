#include "bfar/eval/benchmark_protocol.hpp"

#include <algorithm>
#include <limits>
#include <span>
#include <tuple>
#include <utility>

#include "bfar/core/error.hpp"
#include "bfar/eval/run_batch.hpp"

namespace bfar::eval {
namespace {

double metric_or_inf(const std::optional<double>& v) {
  return v ? *v : std::numeric_limits<double>::infinity();
}

std::size_t frames_of(const io::Sequence& sequence, const BenchmarkConfig& config) {
  return config.frames ? std::min(*config.frames, sequence.size()) : sequence.size();
}

void check(const std::vector<BenchmarkSequence>& sequences, const BenchmarkConfig& config) {
  if (sequences.empty()) throw ConfigError("sequences", "", "needs at least one sequence");
  for (const auto& s : sequences)
    if (s.sequence == nullptr) throw ConfigError("sequence", s.name, "has no sequence");
  if (config.sweep.empty()) throw ConfigError("sweep", "", "needs at least one detector");
}

// A run waiting to be executed, and who it is.
struct Planned {
  DetectorRun run;
  BatchRun batch;
};

Planned plan(const BenchmarkSequence& sequence, const NamedDetector& detector,
             const BenchmarkConfig& config) {
  Planned p;
  p.run.sequence = sequence.name;
  p.run.detector = detector;
  p.batch.sequence = sequence.sequence;
  RunOptions& options = p.batch.options;
  options.odometry = config.odometry;
  options.odometry.features.detector = detector.config;
  odometry::validate(options.odometry);
  options.skip_bad = config.skip_bad;
  if (config.frames) options.end = frames_of(*sequence.sequence, config);
  options.evaluation = config.evaluation;
  if (config.on_scan) options.progress = [&config](std::size_t, std::size_t) { config.on_scan(); };
  return p;
}

// Runs `planned` and hands back the finished runs in the same order.
std::vector<DetectorRun> execute(std::vector<Planned> planned, const BenchmarkConfig& config) {
  std::vector<BatchRun> batch;
  batch.reserve(planned.size());
  for (auto& p : planned) batch.push_back(std::move(p.batch));
  run_batch(batch, config.threads);
  std::vector<DetectorRun> done;
  done.reserve(planned.size());
  for (std::size_t i = 0; i < planned.size(); ++i) {
    planned[i].run.result = std::move(batch[i].result);
    done.push_back(std::move(planned[i].run));
  }
  return done;
}

}  // namespace

std::size_t best_sweep_run(const std::vector<DetectorRun>& runs) {
  if (runs.empty()) throw ConfigError("sweep", "", "needs at least one run");
  const auto key = [&](std::size_t k) {
    const auto& e = runs[k].result.evaluation;
    return std::tuple(metric_or_inf(e ? e->drift.overall.trans_err_pct : std::nullopt),
                      metric_or_inf(e ? e->drift.overall.rot_err_deg_per_100m : std::nullopt),
                      metric_or_inf(e ? std::optional(e->ate.rmse_m) : std::nullopt));
  };
  std::size_t best = 0;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (key(i) < key(best)) best = i;
  return best;
}

std::size_t benchmark_scans(const std::vector<BenchmarkSequence>& sequences,
                            const BenchmarkConfig& config) {
  check(sequences, config);
  std::size_t total = 0;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    const std::size_t frames = frames_of(*sequences[s].sequence, config);
    // The fixed detectors, then the sweep on the first, the learned on the others.
    total += frames * (config.fixed.size() + (s == 0 ? config.sweep.size() : 1));
  }
  return total;
}

BenchmarkResult run_benchmark(const std::vector<BenchmarkSequence>& sequences,
                              const BenchmarkConfig& config) {
  check(sequences, config);
  const std::size_t n = sequences.size(), nf = config.fixed.size();
  std::vector<Planned> phase1;
  phase1.reserve(n * nf + config.sweep.size());
  for (const auto& s : sequences)
    for (const auto& d : config.fixed) phase1.push_back(plan(s, d, config));
  for (const auto& d : config.sweep) phase1.push_back(plan(sequences[0], d, config));
  std::vector<DetectorRun> done = execute(std::move(phase1), config);

  BenchmarkResult result;
  result.fixed.resize(n);
  for (std::size_t s = 0; s < n; ++s)
    for (std::size_t d = 0; d < nf; ++d) result.fixed[s].push_back(std::move(done[s * nf + d]));
  result.sweep.assign(std::make_move_iterator(done.begin() + static_cast<std::ptrdiff_t>(n * nf)),
                      std::make_move_iterator(done.end()));
  result.best = best_sweep_run(result.sweep);

  NamedDetector learned = result.sweep[result.best].detector;
  learned.name = config.learned_name;
  learned.description += " (learned on " + sequences[0].name + ")";
  DetectorRun on_training = result.sweep[result.best];
  on_training.detector = learned;
  result.learned.push_back(std::move(on_training));
  std::vector<Planned> phase2;
  for (std::size_t s = 1; s < n; ++s) phase2.push_back(plan(sequences[s], learned, config));
  if (!phase2.empty())
    for (auto& r : execute(std::move(phase2), config)) result.learned.push_back(std::move(r));
  return result;
}

}  // namespace bfar::eval
