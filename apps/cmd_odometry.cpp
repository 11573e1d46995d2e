// bfar odometry [PATH...]: CFEAR-style radar odometry on dataset sequences,
// evaluated against their ground truth; with no PATH, the built-in benchmark
// (eval/benchmark_protocol.hpp: learn BFAR's (a, b) on the first simulated
// sequence, simulated_sequences.hpp, evaluate on all): several detectors, one
// table.
//
// Runs: one per (sequence, detector). Several runs go in parallel on
// --threads workers (each run single-threaded); a single run uses the
// workers for detection ahead of registration. Either way the trajectories
// do not depend on the thread count (the runs are deterministic).
// Outputs (per run, in OUT/<sequence>[/<detector>]): est_tum.txt,
// est_kitti.txt, gt_tum.txt and gt_kitti.txt when there is ground truth,
// metrics.json and trajectory.png; every file is written atomically.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/apps/interrupt.hpp"
#include "bfar/apps/odometry_preset.hpp"
#include "bfar/apps/simulated_sequences.hpp"
#include "bfar/apps/odometry_outputs.hpp"
#include "bfar/apps/progress.hpp"
#include "bfar/apps/sequence_options.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/eval/benchmark_detectors.hpp"
#include "bfar/eval/benchmark_protocol.hpp"
#include "bfar/eval/evaluation_json.hpp"
#include "bfar/eval/run_batch.hpp"
#include "bfar/eval/sequence_run.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"
#include "bfar/sim/scenario.hpp"

namespace bfar::cli {
namespace {

using eval::kstrongest_of;
using eval::NamedDetector;

struct OdometryCommand {
  std::vector<std::string> paths;
  std::string preset = "cfear3";
  PresetOverrideOptions overrides;
  std::string backend;
  std::string format = "auto";
  std::optional<double> resolution;
  DetectorOptions detector;
  std::string out;
  int threads = 0;
  bool json = false;
  bool quiet = false;
  bool no_plot = false;
  bool skip_bad = false;
  std::optional<std::size_t> frames;
  std::size_t start = 0;  ///< first scan (0-based)
  std::size_t every = 1;  ///< every N-th scan (a lower frame rate)
  std::vector<std::string> scenarios = {"urban", "highway", "open"};
  double length_m = kBenchmarkLengthM;
  int step = 10;
  std::vector<double> lengths;
};

struct Run {
  const io::Sequence* sequence = nullptr;
  std::string sequence_name;
  NamedDetector detector;
  odometry::OdometryConfig config;
  eval::RunResult result;
};

eval::EvaluationConfig evaluation_config(const OdometryCommand& cmd) {
  eval::EvaluationConfig e;
  e.drift.step = cmd.step;
  if (!cmd.lengths.empty()) e.drift.lengths_m = cmd.lengths;
  with_options([](const std::string& field) { return field == "step" ? "--step" : "--lengths"; },
               [&] { eval::validate(e); });
  return e;
}

// Runs every run in `runs` (in parallel across runs when there are several).
void execute(std::vector<Run*>& runs, const OdometryCommand& cmd,
             const eval::EvaluationConfig& evaluation, Progress& progress) {
  std::vector<eval::BatchRun> batch(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& run = *runs[i];
    eval::RunOptions& options = batch[i].options;
    batch[i].sequence = run.sequence;
    options.odometry = run.config;
    options.skip_bad = cmd.skip_bad;
    if (cmd.frames) options.end = std::min(*cmd.frames, run.sequence->size());
    options.begin = cmd.start;
    options.every = cmd.every;
    options.evaluation = evaluation;
    options.progress = [&](std::size_t, std::size_t) { progress.advance(); };
    options.cancelled = [] { return interrupted(); };
  }
  eval::run_batch(batch, cmd.threads);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i]->result = std::move(batch[i].result);
}

// The scans a run processes: --start, then every --every-th scan before --frames.
std::size_t frames_of(const Run& run, const OdometryCommand& cmd) {
  const std::size_t size = run.sequence->size();
  return io::strided_count(cmd.start, cmd.frames ? std::min(*cmd.frames, size) : size, cmd.every);
}

std::optional<double> trans_of(const Run& r) {
  return r.result.evaluation ? r.result.evaluation->drift.overall.trans_err_pct : std::nullopt;
}
std::optional<double> rot_of(const Run& r) {
  return r.result.evaluation ? r.result.evaluation->drift.overall.rot_err_deg_per_100m
                             : std::nullopt;
}
const eval::RpeResult* rpe_of(const Run& r) {
  return r.result.evaluation && r.result.evaluation->rpe ? &*r.result.evaluation->rpe : nullptr;
}
// One field of the run's per-pair RPE, nullopt without one.
std::optional<double> rpe_field(const Run& r, double eval::RpeResult::*field) {
  const eval::RpeResult* e = rpe_of(r);
  return e ? std::optional((*e).*field) : std::nullopt;
}
std::optional<double> ate_of(const Run& r) {
  if (!r.result.evaluation) return std::nullopt;
  return r.result.evaluation->ate.rmse_m;
}

nlohmann::json number_or_null(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json run_json(const Run& run) {
  const auto& r = run.result;
  nlohmann::json stages = {{"detect", r.stage_ms.detect_ms},
                           {"points", r.stage_ms.points_ms},
                           {"motion_comp", r.stage_ms.motion_comp_ms},
                           {"surface", r.stage_ms.surface_ms},
                           {"registration", r.stage_ms.registration_ms},
                           {"total", r.stage_ms.total_ms}};
  return {{"sequence", run.sequence_name},
          {"detector", run.detector.name},
          {"detector_config", run.detector.description},
          {"odometry_config", describe(run.config)},
          {"frames", r.frames},
          {"trans_err_pct", number_or_null(trans_of(run))},
          {"rot_err_deg_per_100m", number_or_null(rot_of(run))},
          {"ate_m", number_or_null(ate_of(run))},
          {"rpe", rpe_of(run) ? eval::to_json(*rpe_of(run)) : nlohmann::json(nullptr)},
          {"hz", r.hz},
          {"wall_s", r.wall_s},
          {"degenerate", r.degenerate},
          {"flagged", r.flagged.size()},
          {"interrupted", r.cancelled},
          {"detections_per_scan", r.mean_detections},
          {"stage_ms", stages}};
}

std::string cell(const std::optional<double>& v, int precision) {
  if (!v || !std::isfinite(*v)) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << *v;
  return s.str();
}

void print_table(const std::vector<const Run*>& runs, std::ostream& os) {
  char line[512];
  // RPE columns: per consecutive pair, mean % of the motion, worst m, mean deg.
  // The sequence column fits the longest name (real folder names are long).
  int width = 16;
  for (const Run* run : runs) width = std::max(width, static_cast<int>(run->sequence_name.size()));
  std::snprintf(line, sizeof line, "%-*s %-14s %7s %8s %9s %8s %6s %7s %7s %7s %9s %6s\n", width,
                "sequence", "detector", "frames", "drift %", "deg/100m", "ATE m", "RPE %",
                "worst m", "deg/pr", "Hz", "det/scan", "degen");
  os << line;
  for (const Run* run : runs) {
    const auto& r = run->result;
    std::snprintf(line, sizeof line,
                  "%-*s %-14s %7zu %8s %9s %8s %6s %7s %7s %7.1f %9.0f %6zu\n", width,
                  run->sequence_name.c_str(), run->detector.name.c_str(), r.frames,
                  cell(trans_of(*run), 2).c_str(), cell(rot_of(*run), 2).c_str(),
                  cell(ate_of(*run), 2).c_str(), cell(rpe_field(*run, &eval::RpeResult::trans_mean_pct), 2).c_str(),
                  cell(rpe_field(*run, &eval::RpeResult::trans_max_m), 3).c_str(),
                  cell(rpe_field(*run, &eval::RpeResult::rot_mean_deg), 3).c_str(), r.hz,
                  r.mean_detections, r.degenerate);
    os << line;
  }
}

// Mean over sequences of each detector's metrics (the CFEAR / pyboreas way).
struct DetectorSummary {
  std::string name;
  std::optional<double> trans, rot, ate;
  double hz = 0.0;
  std::size_t sequences = 0;
};

std::vector<DetectorSummary> summarize(const std::vector<const Run*>& runs) {
  std::vector<DetectorSummary> out;
  for (const Run* run : runs) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const DetectorSummary& s) { return s.name == run->detector.name; });
    if (it == out.end()) {
      out.push_back({run->detector.name, 0.0, 0.0, 0.0, 0.0, 0});
      it = out.end() - 1;
    }
    const auto add = [](std::optional<double>& sum, const std::optional<double>& v) {
      if (sum && v) *sum += *v;
      else sum.reset();  // a sequence without a value makes the mean undefined
    };
    add(it->trans, trans_of(*run));
    add(it->rot, rot_of(*run));
    add(it->ate, ate_of(*run));
    it->hz += run->result.hz;
    ++it->sequences;
  }
  for (auto& s : out) {
    const double n = static_cast<double>(s.sequences);
    if (s.trans) *s.trans /= n;
    if (s.rot) *s.rot /= n;
    if (s.ate) *s.ate /= n;
    s.hz /= n;
  }
  return out;
}

void print_summary(const std::vector<DetectorSummary>& summary, std::ostream& os) {
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %8s %9s %8s %7s\n", "detector", "drift %", "deg/100m",
                "ATE m", "Hz");
  os << line;
  for (const auto& s : summary) {
    std::snprintf(line, sizeof line, "%-14s %8s %9s %8s %7.1f\n", s.name.c_str(),
                  cell(s.trans, 2).c_str(), cell(s.rot, 2).c_str(), cell(s.ate, 2).c_str(), s.hz);
    os << line;
  }
}

void write_outputs(const std::vector<const Run*>& runs, const OdometryCommand& cmd,
                   bool per_detector_folders) {
  if (cmd.out.empty()) return;
  for (const Run* run : runs) {
    std::filesystem::path dir = std::filesystem::path(cmd.out) / run->sequence_name;
    if (per_detector_folders) dir /= run->detector.name;
    RunOutputs outputs{run->sequence_name, run->detector.name, run->detector.description,
                       run->result, run_json(*run)};
    write_run_outputs(dir, outputs, !cmd.no_plot);
  }
}

void run_datasets(const OdometryCommand& cmd, const CLI::App& sub) {
  const std::optional<DetectorConfig> detector = custom_detector(sub, cmd.detector);
  const eval::EvaluationConfig evaluation = evaluation_config(cmd);
  std::vector<std::unique_ptr<io::Sequence>> sequences;
  std::vector<Run> runs;
  runs.reserve(cmd.paths.size());
  const io::SequenceOptions open_options = sequence_options(cmd.format, cmd.resolution);
  for (const auto& path : cmd.paths) {
    sequences.push_back(std::make_unique<io::Sequence>(open_sequence(path, open_options)));
    const io::Sequence& seq = *sequences.back();
    Run run;
    run.sequence = &seq;
    run.sequence_name = seq.root().filename().string();
    run.config = odometry_config_for(cmd.preset, cmd.overrides, seq.format());
    run.config.features.backend = cmd.backend;
    if (detector) run.config.features.detector = *detector;
    const DetectorConfig& d = run.config.features.detector;
    run.detector = d.detector == DetectorKind::kstrongest
                       ? kstrongest_of(d)
                       : NamedDetector{std::string(to_string(d.detector)), d, describe(d)};
    odometry::validate(run.config.features);  // the rest: odometry_config_for
    runs.push_back(std::move(run));
  }
  std::vector<Run*> todo;
  std::size_t total = 0;
  for (auto& r : runs) {
    todo.push_back(&r);
    const std::size_t frames = frames_of(r, cmd);
    if (frames == 0)
      throw ConfigError("--start", std::to_string(cmd.start),
                        "leaves no scans of " + r.sequence_name + " to run (" +
                            std::to_string(r.sequence->size()) + " scans" +
                            (cmd.frames ? ", --frames " + std::to_string(*cmd.frames) : "") + ")");
    total += frames;
  }
  if (!cmd.out.empty()) check_output_folder(cmd.out);  // fail now, not after the run
  InterruptGuard guard;
  {
    Progress progress("odometry", total, !cmd.json && !cmd.quiet);
    execute(todo, cmd, evaluation, progress);
  }
  std::vector<const Run*> done(todo.begin(), todo.end());
  write_outputs(done, cmd, false);
  if (cmd.json) {
    nlohmann::json j = {{"runs", nlohmann::json::array()}};
    for (const Run* r : done) j["runs"].push_back(run_json(*r));
    std::cout << j.dump(2) << "\n";
  } else {
    print_table(done, std::cout);
    for (const Run* r : done) {
      if (!r->result.skipped.empty())
        std::cout << r->sequence_name << ": skipped " << r->result.skipped.size()
                  << " unreadable scan(s), first: " << r->result.skipped.front().reason << "\n";
      if (!r->result.flagged.empty())
        std::cout << r->sequence_name << ": " << r->result.flagged.size()
                  << " scan(s) flagged and not registered, first: scan "
                  << r->result.flagged.front().index << " ("
                  << r->result.flagged.front().faults.names() << ")\n";
    }
    if (!cmd.out.empty()) std::cout << "outputs in " << cmd.out << "\n";
  }
  std::size_t processed = 0;
  for (const Run* r : done) processed += r->result.frames;
  if (interrupted())
    throw Interrupted("interrupted: stopped after " + std::to_string(processed) + " of " +
                      std::to_string(total) + " scans" +
                      (cmd.out.empty() ? std::string()
                                       : "; the outputs in " + cmd.out + " hold those scans"));
}

// A finished protocol run as the table, the JSON and the outputs take it;
// `odometry` is the protocol's config, which ran with the run's detector.
Run run_of(eval::DetectorRun&& r, const odometry::OdometryConfig& odometry) {
  Run run;
  run.sequence_name = std::move(r.sequence);
  run.config = odometry;
  run.config.features.detector = r.detector.config;
  run.detector = std::move(r.detector);
  run.result = std::move(r.result);
  return run;
}

// The protocol's result as printed: per sequence bfar-paper, bfar-best, then
// the other fixed detectors; and the sweep bfar-best was chosen from.
struct BenchmarkTable {
  std::vector<Run> rows;
  std::vector<Run> sweep;
  std::string learned;          ///< the sweep detector's own name
  eval::NamedDetector best;     ///< as named in the rows
  std::string trained_on;
};

BenchmarkTable table_of(eval::BenchmarkResult&& result, const eval::BenchmarkConfig& config,
                        const std::string& trained_on) {
  const std::size_t fixed = config.fixed.size();
  const auto run_of = [&config](eval::DetectorRun&& r) {
    return cli::run_of(std::move(r), config.odometry);
  };
  BenchmarkTable t;
  t.learned = result.sweep[result.best].detector.name;
  t.best = result.learned.front().detector;
  t.trained_on = trained_on;
  for (std::size_t s = 0; s < result.fixed.size(); ++s) {
    t.rows.push_back(run_of(std::move(result.fixed[s][0])));  // bfar-paper
    t.rows.push_back(run_of(std::move(result.learned[s])));
    for (std::size_t d = 1; d < fixed; ++d) t.rows.push_back(run_of(std::move(result.fixed[s][d])));
  }
  for (auto& r : result.sweep) t.sweep.push_back(run_of(std::move(r)));
  return t;
}

void print_benchmark_json(const BenchmarkTable& t, const std::vector<const Run*>& table,
                          const std::vector<DetectorSummary>& summary) {
  nlohmann::json j = {{"runs", nlohmann::json::array()}, {"summary", nlohmann::json::array()}};
  for (const Run* r : table) j["runs"].push_back(run_json(*r));
  for (const auto& s : summary)
    j["summary"].push_back({{"detector", s.name},
                            {"trans_err_pct", number_or_null(s.trans)},
                            {"rot_err_deg_per_100m", number_or_null(s.rot)},
                            {"ate_m", number_or_null(s.ate)},
                            {"hz", s.hz},
                            {"sequences", s.sequences}});
  nlohmann::json sweep_json = nlohmann::json::array();
  for (const Run& r : t.sweep)
    sweep_json.push_back({{"detector", r.detector.name},
                          {"a", r.detector.config.scale},
                          {"b", r.detector.config.offset},
                          {"trans_err_pct", number_or_null(trans_of(r))},
                          {"rot_err_deg_per_100m", number_or_null(rot_of(r))},
                          {"ate_m", number_or_null(ate_of(r))}});
  j["sweep"] = {{"learned_on", t.trained_on},
                {"best", t.learned},
                {"a", t.best.config.scale},
                {"b", t.best.config.offset},
                {"runs", sweep_json}};
  std::cout << j.dump(2) << "\n";
}

void run_benchmark(const OdometryCommand& cmd) {
  const eval::EvaluationConfig evaluation = evaluation_config(cmd);
  std::vector<sim::Scenario> scenarios;
  for (const auto& name : cmd.scenarios) {
    scenarios.push_back(with_option("--scenarios", [&] { return sim::parse_scenario(name); }));
  }
  if (scenarios.empty()) throw ConfigError("--scenarios", "", "needs at least one scenario");
  const auto cache = benchmark_cache_dir();
  std::vector<std::unique_ptr<io::Sequence>> sequences;
  std::vector<eval::BenchmarkSequence> named;
  for (auto s : scenarios) {
    sequences.push_back(std::make_unique<io::Sequence>(
        io::Sequence::open(benchmark_sequence(cache, s, cmd.threads, cmd.json || cmd.quiet, cmd.length_m))));
    named.push_back({std::string(sim::scenario_name(s)), sequences.back().get()});
  }

  eval::BenchmarkConfig config;
  config.odometry = odometry_config_for(cmd.preset, cmd.overrides, io::DatasetFormat::oxford);
  config.odometry.features.backend = cmd.backend;
  config.fixed = {eval::paper_bfar(), eval::kstrongest_of(config.odometry.features.detector),
                  eval::cfar_at(1e-2), eval::cfar_at(1e-4)};
  config.sweep = eval::bfar_sweep();
  config.frames = cmd.frames;
  config.skip_bad = cmd.skip_bad;
  config.evaluation = evaluation;
  config.threads = cmd.threads;
  Progress progress("odometry benchmark", eval::benchmark_scans(named, config),
                    !cmd.json && !cmd.quiet);
  config.on_scan = [&] { progress.advance(); };
  const BenchmarkTable t =
      table_of(eval::run_benchmark(named, config), config, named.front().name);
  progress.finish();

  std::vector<const Run*> table;
  for (const Run& r : t.rows) table.push_back(&r);
  write_outputs(table, cmd, true);
  const auto summary = summarize(table);
  if (cmd.json) {
    print_benchmark_json(t, table, summary);
    return;
  }
  const odometry::SurfaceSettings& surface = config.odometry.surface;
  std::cout << "bfar odometry benchmark: preset " << cmd.preset << " (r " << surface.grid_resolution_m
            << " m, f " << surface.resample_factor
            << (odometry::keyframes_resampled(surface)
                    ? ", keyframes f " + number_text(surface.keyframe_resample_factor)
                    : std::string())
            << ", s " << config.odometry.keyframes.window_size
            << ", " << odometry::to_string(config.odometry.registration.cost) << "), "
            << sequences.size()
            << " simulated sequences of >= " << cmd.length_m << " m (cached in "
            << cache.string() << ")\n";
  std::cout << "drift: KITTI segments 100..800 m, every " << cmd.step
            << " frames; Hz: 1000 / odometry ms per scan, one thread\n\n";
  print_table(table, std::cout);
  std::cout << "\nmean of sequences:\n";
  print_summary(summary, std::cout);
  std::cout << "\nbfar-best = " << t.learned << " (a = " << t.best.config.scale
            << ", b = " << t.best.config.offset << "), the smallest drift of "
            << t.sweep.size() << " (a, b) on " << t.trained_on << " only\n";
  for (const auto& d : config.fixed) std::cout << "  " << d.name << ": " << d.description << "\n";
  if (!cmd.out.empty()) std::cout << "outputs in " << cmd.out << "\n";
}

}  // namespace

void add_odometry_command(CLI::App& app) {
  auto cmd = std::make_shared<OdometryCommand>();
  CLI::App* sub = app.add_subcommand(
      "odometry",
      "Radar odometry (CFEAR-style) on dataset sequences; without PATH, the built-in benchmark on "
      "simulated sequences comparing detectors");
  sub->add_option("paths", cmd->paths,
                  "Sequence folders (Oxford, Boreas, MulRan, RADIATE; detected from the layout)");
  sub->add_option("--preset", cmd->preset,
                  "Odometry parameters: cfear1, cfear2 or cfear3 (CFEAR T-RO Table I; "
                  "cfear3: k-strongest k=40 z_min=60, P2P, 4 keyframes)")
      ->capture_default_str();
  sub->add_option("--backend", cmd->backend, "Detector backend (default: the active one)");
  sub->add_option("--format", cmd->format, "Dataset layout: auto | oxford | boreas | mulran | radiate")
      ->capture_default_str();
  sub->add_option("--resolution", cmd->resolution,
                  "Metres per range bin [default: the dataset preset's; Oxford 0.0438, its SDK 0.0432]");
  add_preset_override_options(*sub, cmd->overrides);
  add_detector_options(*sub, cmd->detector, DetectorDefaults::preset);
  sub->add_option("--out", cmd->out,
                  "Write trajectories, metrics.json and trajectory.png per run into this folder");
  sub->add_option("--threads", cmd->threads, "Workers; 0 = BFAR_THREADS or all cores")
      ->check(CLI::Range(0, 1024));
  sub->add_option("--frames", cmd->frames,
                  "Use only the first N scans of each sequence (those before scan N with --start)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--start", cmd->start,
                  "Begin at scan K (0-based; --frames still ends before scan N)")
      ->capture_default_str();
  sub->add_option("--every", cmd->every,
                  "Use every N-th scan (K, K+N, K+2N, ... before --frames): a lower frame rate; "
                  "the ground truth is composed across the skipped scans")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  sub->add_option("--scenarios", cmd->scenarios,
                  "Benchmark: simulated scenarios (urban, highway, open, tunnel)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--length", cmd->length_m,
                  "Benchmark: simulated metres per sequence (shorter: a quick look; the "
                  "KITTI drift needs --lengths below it)")
      ->check(CLI::Range(10.0, 100000.0))
      ->capture_default_str();
  sub->add_option("--step", cmd->step, "KITTI drift: a segment start every N frames")
      ->capture_default_str();
  sub->add_option("--lengths", cmd->lengths, "KITTI drift: segment lengths in m (default 100..800)")
      ->delimiter(',');
  sub->add_flag("--skip-bad", cmd->skip_bad, "Skip unreadable scans (reported) instead of failing");
  sub->add_flag("--no-plot", cmd->no_plot, "Do not write trajectory.png");
  sub->add_flag("--quiet", cmd->quiet, "No progress bar");
  sub->add_flag("--json", cmd->json, "Print JSON on stdout");
  sub->callback([cmd, sub] {
    check_threads_option(cmd->threads);
    if (cmd->paths.empty()) {
      if (cmd->every != 1 || cmd->start != 0)
        throw ConfigError(cmd->every != 1 ? "--every" : "--start",
                          std::to_string(cmd->every != 1 ? cmd->every : cmd->start),
                          "applies to dataset sequences (PATH), not to the built-in benchmark");
      run_benchmark(*cmd);
    } else {
      run_datasets(*cmd, *sub);
    }
  });
}

}  // namespace bfar::cli
