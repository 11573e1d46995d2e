#include "bfar/apps/experiments_plan.hpp"

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/odometry_preset.hpp"
#include "bfar/apps/simulated_sequences.hpp"
#include "bfar/apps/progress.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/eval/grid/store.hpp"
#include "bfar/core/error.hpp"
#include "bfar/core/threshold_math.hpp"
#include "bfar/sim/scenario.hpp"

namespace bfar::cli {
namespace {

void check_config(const ExperimentsConfig& c) {
  if (c.sequences.empty() && c.scenarios.empty())
    throw ConfigError("--scenarios", "", "needs at least one scenario (or --sequences)");
  if (c.cfar_pfa.empty()) throw ConfigError("--cfar-pfa", "", "the list is empty");
  for (double p : c.cfar_pfa)
    if (!(p > 0.0 && p < 1.0))
      throw ConfigError("--cfar-pfa", number_text(p), "must be in (0, 1)");
  if (c.cfar_train.empty()) throw ConfigError("--cfar-train", "", "the list is empty");
  for (int t : c.cfar_train)
    if (t < 1 || t > kMaxTrainPerSide)
      throw ConfigError("--cfar-train", std::to_string(t),
                        "must be in [1, " + std::to_string(kMaxTrainPerSide) + "]");
}

}  // namespace

eval::EvaluationConfig ExperimentsConfig::default_evaluation() {
  eval::EvaluationConfig e;
  e.drift.lengths_m = {25, 50, 100};
  e.drift.step = 4;
  return e;
}

ExperimentsConfig ExperimentsConfig::quick() {
  ExperimentsConfig c;
  c.scenarios = {"urban", "open"};
  c.frames = 40;
  c.evaluation.drift.lengths_m = {20, 40, 80};
  c.a = {0.25, 1, 3};
  c.b = {10, 20, 40};
  c.cfar_pfa = {1e-2, 1e-3, 1e-4};
  c.cfar_train = {10};
  return c;
}

ExperimentsData prepare_experiments(const ExperimentsConfig& config, bool quiet) {
  check_config(config);
  ExperimentsData data;
  data.config = config;
  data.threads = resolve_thread_count(config.threads);

  // Sequences: dataset folders, or the cached simulated benchmark ones.
  std::vector<std::pair<std::string, std::filesystem::path>> folders;
  if (!config.sequences.empty()) {
    for (const auto& path : config.sequences)
      folders.emplace_back(std::filesystem::path(path).filename().string(), path);
  } else {
    const auto cache = benchmark_cache_dir();
    for (const auto& name : config.scenarios) {
      const sim::Scenario scenario =
          with_option("--scenarios", [&] { return sim::parse_scenario(name); });
      folders.emplace_back(name, benchmark_sequence(cache, scenario, data.threads, quiet));
    }
  }
  for (auto& [name, path] : folders) {
    ExperimentSequence s;
    s.name = name;
    s.sequence = std::make_unique<io::Sequence>(io::Sequence::open(path));
    s.frames = config.frames == 0 ? s.sequence->size()
                                  : std::min(config.frames, s.sequence->size());
    s.scans = std::make_shared<eval::GridScans>(*s.sequence, s.frames);
    s.odometry = odometry_preset_for(config.preset, s.sequence->format());
    data.sequences.push_back(std::move(s));
  }

  // The BFAR grid.
  eval::GridSetup setup;
  setup.spec.a = config.a;
  setup.spec.b = config.b;
  setup.spec.pfa_convention = eval::PfaConvention::paper;
  setup.spec.metric = eval::GridMetric::trans;
  for (const auto& s : data.sequences)
    setup.sequences.push_back({s.sequence.get(), s.odometry, s.scans});
  setup.evaluation = config.evaluation;
  if (config.frames > 0) setup.frames = config.frames;
  const FieldOptions grid_options{{"a", "--a"},
                                  {"b", "--b"},
                                  {"lengths_m", "--lengths"},
                                  {"step", "--step"},
                                  {"frames", "--frames"}};
  with_options(grid_options, [&] { data.grid = std::make_unique<eval::Grid>(std::move(setup)); });

  // CA-CFAR at every (window, Pfa), then k-strongest, on every sequence.
  for (int train : config.cfar_train)
    for (double pfa : config.cfar_pfa)
      for (std::size_t s = 0; s < data.sequences.size(); ++s) {
        ExperimentRun r;
        r.family = "cfar";
        r.label = "CA-CFAR N=" + std::to_string(2 * train);
        r.detector = ca_cfar(pfa, train);
        r.train = train;
        r.pfa = pfa;
        r.sequence = s;
        data.runs.push_back(std::move(r));
      }
  for (std::size_t s = 0; s < data.sequences.size(); ++s) {
    ExperimentRun r;
    r.family = "kstrongest";
    r.detector = data.sequences[s].odometry.features.detector;
    r.label = "k=" + std::to_string(r.detector.k) + " z_min=" + number_text(r.detector.z_min);
    r.sequence = s;
    data.runs.push_back(std::move(r));
  }
  return data;
}

void run_experiments(ExperimentsData& data, const std::filesystem::path& grid_csv, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  eval::GridStore store(grid_csv);
  if (data.config.restart) store.clear();
  const eval::GridPlan plan = eval::plan_grid(*data.grid, store);
  std::size_t total = plan.pending_scans;
  for (const auto& r : data.runs) total += data.sequences[r.sequence].frames;
  Progress progress("experiments", total, !quiet);

  eval::GridRunOptions options;
  options.threads = static_cast<std::size_t>(data.threads);
  options.progress = [&](std::size_t scans) { progress.advance(scans); };
  data.grid_outcome = eval::run_grid(*data.grid, store, options);

  // The other runs, longest sequences first, on the same number of workers.
  std::vector<std::size_t> order(data.runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return data.sequences[data.runs[x].sequence].frames >
           data.sequences[data.runs[y].sequence].frames;
  });
  eval::GridQueue queue(order);
  std::mutex error_mutex;
  std::exception_ptr error;
  const std::function<void()> on_scan = [&] { progress.advance(1); };
  const auto worker = [&] {
    while (const auto i = queue.next()) {
      try {
        ExperimentRun& run = data.runs[*i];
        const ExperimentSequence& seq = data.sequences[run.sequence];
        eval::RunOptions o;
        o.odometry = seq.odometry;
        o.odometry.features.detector = run.detector;
        o.evaluation = data.config.evaluation;
        eval::GridRow key;
        key.a = run.detector.scale;
        key.b = run.detector.offset;
        key.sequence = seq.name;
        run.row = eval::row_of(key, eval::run_on_scans(*seq.sequence, seq.scans->scans(), o,
                                                       on_scan));
      } catch (...) {
        queue.stop();
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const std::size_t workers =
      std::max<std::size_t>(1, std::min<std::size_t>(data.threads, order.size()));
  tbb::task_arena arena(static_cast<int>(workers));
  arena.execute([&] {
    tbb::task_group group;
    for (std::size_t w = 0; w < workers; ++w) group.run(worker);
    group.wait();
  });
  if (error) std::rethrow_exception(error);
  progress.finish();
  data.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace bfar::cli
