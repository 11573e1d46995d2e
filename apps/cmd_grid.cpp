// bfar grid DATASET... (--a LIST | --pfa-ub LIST) --b LIST: the paper's
// parameter learning — CFEAR-style odometry for every BFAR (a, b) on every
// training sequence, judged by one metric averaged over the sequences.
//
// Jobs (one per (a, b, sequence), each single-threaded) run on --threads
// oneTBB workers, or, when mpirun / srun started the process, on every MPI
// rank (eval/grid/mpi.hpp; --threads is then ignored: start one rank per
// core). Results go to OUT/grid.csv one row per finished job, rewritten
// atomically, so an interrupted grid resumes where it stopped (rows of
// another configuration are refused; --restart discards them). At the end
// OUT/heatmap_<metric>.png (the paper's error surface) and OUT/grid.json
// (what --json prints) are written, atomically.
//
// a and Pfa_ub: --a is the scale on the *mean* of the training cells (what
// the detector multiplies, and what the paper's a column is applied to).
// --pfa-ub turns each bound into an a: --pfa-convention exact (default) solves
// Pfa_ub(a) = P for exponential noise in the power domain, CA:
// (1 + a/n)^-n = P; --pfa-convention paper reads a in the sum convention,
// (1 + a)^-n = P, as the paper's Pfa_ub column does (with the default window
// of 10 + 2 cells per side, n = 20: a = 1 <-> 9.5e-7).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/apps/odometry_preset.hpp"
#include "bfar/apps/detector_options.hpp"
#include "bfar/apps/experiments_lists.hpp"
#include "bfar/apps/progress.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/eval/grid/job.hpp"
#include "bfar/eval/grid/mpi.hpp"
#include "bfar/eval/grid/runner.hpp"
#include "bfar/eval/grid/store.hpp"
#include "bfar/eval/grid/summary.hpp"
#include "bfar/io/atomic_file.hpp"
#include "bfar/io/sequence.hpp"
#include "bfar/core/error.hpp"
#include "bfar/odometry/config.hpp"

namespace bfar::cli {
namespace {

namespace fs = std::filesystem;

struct GridCommand {
  std::vector<std::string> paths;
  std::string a, pfa_ub, b;
  std::string pfa_convention = "exact";
  std::string estimator = "ca";
  std::string domain{to_string(eval::GridSpec::paper_window().domain)};
  int train = eval::GridSpec::paper_window().train;
  int guard = eval::GridSpec::paper_window().guard;
  std::optional<int> min_train, rank;
  std::vector<int> trim;
  double min_range = 0.0;
  std::optional<double> max_range;
  std::string preset = "cfear3";
  PresetOverrideOptions overrides;
  std::string backend;
  std::string metric = "trans";
  int threads = 0;
  std::optional<std::size_t> frames;
  int step = 10;
  std::vector<double> lengths;
  std::string out = "bfar-grid";
  bool restart = false, no_plot = false, quiet = false, json = false;
};

// The command-line option of a library field.
std::string option_of(const std::string& field) {
  if (field == "a") return "--a";
  if (field == "b") return "--b";
  if (field == "pfa_ub") return "--pfa-ub";
  if (field == "pfa_convention") return "--pfa-convention";
  if (field == "step") return "--step";
  if (field == "lengths_m") return "--lengths";
  if (field == "frames") return "--frames";
  if (field == "threads") return "--threads";
  if (field == "sequence" || field == "sequences") return "DATASET";
  return option_for_field(field);
}

eval::GridSpec spec_of(const GridCommand& cmd) {
  eval::GridSpec spec;
  if (!cmd.a.empty()) spec.a = parse_number_list(cmd.a, "--a");
  if (!cmd.pfa_ub.empty()) spec.pfa_ub = parse_number_list(cmd.pfa_ub, "--pfa-ub");
  if (!cmd.b.empty()) spec.b = parse_number_list(cmd.b, "--b");
  spec.pfa_convention = eval::parse_pfa_convention(cmd.pfa_convention, "--pfa-convention");
  spec.metric = eval::parse_grid_metric(cmd.metric, "--metric");
  DetectorConfig& d = spec.detector;
  d.estimator = parse_estimator(cmd.estimator, "--estimator");
  d.domain = parse_domain(cmd.domain, "--domain");
  d.train = cmd.train;
  d.guard = cmd.guard;
  d.min_train_cells = cmd.min_train;
  d.rank = cmd.rank;
  if (cmd.trim.size() == 2) {
    d.trim_lo = cmd.trim[0];
    d.trim_hi = cmd.trim[1];
  }
  d.min_range_m = cmd.min_range;
  if (cmd.max_range) d.max_range_m = *cmd.max_range;
  return spec;
}

odometry::OdometryConfig preset_for(const GridCommand& cmd, io::DatasetFormat format) {
  odometry::OdometryConfig c = odometry_config_for(cmd.preset, cmd.overrides, format);
  c.features.backend = cmd.backend;
  return c;
}

std::string cell_text(const std::optional<double>& v, int precision) {
  if (!v) return "-";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << *v;
  return s.str();
}

void print_table(const eval::Grid& grid, const std::vector<eval::GridCell>& cells,
                 std::optional<std::size_t> best, eval::GridMetric metric, std::ostream& os) {
  const bool by_pfa = !grid.spec().pfa_ub.empty();
  char line[256];
  std::snprintf(line, sizeof line, "  %10s %10s %8s %9s %10s %8s\n", by_pfa ? "pfa_ub" : "",
                "a", "b", "drift %", "deg/100m", "ATE m");
  os << line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto& c = cells[i];
    const std::string pfa = c.point.pfa_ub ? number_text(*c.point.pfa_ub) : "";
    std::snprintf(line, sizeof line, "%s %10s %10.4g %8g %9s %10s %8s\n",
                  best && *best == i ? "*" : " ", pfa.c_str(), c.point.a, c.point.b,
                  cell_text(c.trans_err_pct, 3).c_str(),
                  cell_text(c.rot_err_deg_per_100m, 3).c_str(), cell_text(c.ate_m, 3).c_str());
    os << line;
  }
  os << "mean over " << grid.sequences() << " training sequence(s); * = best "
     << eval::metric_label(metric) << "\n";
}

void run(const GridCommand& cmd) {
  check_threads_option(cmd.threads);
  std::vector<std::unique_ptr<io::Sequence>> sequences;
  eval::GridSetup setup;
  with_options(option_of, [&] {
    setup.spec = spec_of(cmd);
    eval::validate(setup.spec);
    for (const auto& path : cmd.paths) {
      sequences.push_back(std::make_unique<io::Sequence>(io::Sequence::open(path)));
      setup.sequences.push_back(
          {sequences.back().get(), preset_for(cmd, sequences.back()->format()), nullptr});
    }
    setup.evaluation.drift.step = cmd.step;
    if (!cmd.lengths.empty()) setup.evaluation.drift.lengths_m = cmd.lengths;
    setup.frames = cmd.frames;
  });
  const eval::GridMetric metric = setup.spec.metric;
  const eval::GridSpec spec = setup.spec;
  std::optional<eval::Grid> grid;
  with_options(option_of, [&] { grid.emplace(std::move(setup)); });

  const fs::path out(cmd.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError(out.string(), "cannot create the output folder: " + ec.message());
  const fs::path csv = out / "grid.csv";

  std::unique_ptr<Progress> progress;
  eval::GridRunOptions options;
  options.threads = static_cast<std::size_t>(resolve_thread_count(cmd.threads));
  options.restart = cmd.restart;
  options.on_plan = [&](const eval::GridPlan& plan) {
    progress = std::make_unique<Progress>("grid", plan.pending_scans, !cmd.json && !cmd.quiet);
  };
  options.progress = [&](std::size_t scans) {
    if (progress) progress->advance(scans);
  };

  eval::GridOutcome outcome;
  int ranks = 0;
  std::unique_ptr<eval::MpiSession> mpi;
  if (eval::launched_by_mpi()) {
    mpi = std::make_unique<eval::MpiSession>();
    ranks = mpi->size();
    outcome = eval::run_grid_mpi(*grid, csv, options, *mpi);
    if (!outcome.root) return;  // rank 0 reports
  } else {
    eval::GridStore store(csv);
    outcome = eval::run_grid(*grid, store, options);
  }
  if (progress) progress->finish();

  const auto cells = eval::grid_cells(*grid, outcome.rows);
  const auto best = eval::best_cell(cells, metric);
  const fs::path heatmap = out / ("heatmap_" + std::string(eval::to_string(metric)) + ".png");
  bool plotted = false;
  if (!cmd.no_plot && best) {
    eval::plot_grid_heatmap(heatmap, spec, cells, metric);
    plotted = true;
  }
  nlohmann::json j = eval::grid_json(*grid, outcome, metric);
  j["csv"] = csv.string();
  j["heatmap"] = plotted ? nlohmann::json(heatmap.string()) : nlohmann::json(nullptr);
  j["mpi_ranks"] = ranks;
  io::write_text_atomically(out / "grid.json", j.dump(2) + "\n");
  if (cmd.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "bfar grid: " << eval::describe_window(spec.detector) << ", preset " << cmd.preset
            << ", " << grid->points().size() << " cells x " << grid->sequences()
            << " sequence(s)\n";
  print_table(*grid, cells, best, metric, std::cout);
  if (best)
    std::cout << "best: a = " << number_text(cells[*best].point.a)
              << ", b = " << number_text(cells[*best].point.b) << "\n";
  else
    std::cout << "best: none (no cell has a " << eval::metric_label(metric)
              << "; sequences too short for --lengths?)\n";
  std::cout << "jobs: " << outcome.jobs_run << " run, "
            << outcome.jobs_total - outcome.jobs_run << " reused of " << outcome.jobs_total;
  if (ranks > 0) std::cout << " on " << ranks << " MPI ranks";
  else std::cout << " on " << outcome.workers << " worker(s)";
  std::cout << " in " << cell_text(outcome.wall_s, 1) << " s\n";
  std::cout << "results: " << csv.string();
  if (plotted) std::cout << ", " << heatmap.string();
  std::cout << ", " << (out / "grid.json").string() << "\n";
}

}  // namespace

void add_grid_command(CLI::App& app) {
  auto cmd = std::make_shared<GridCommand>();
  CLI::App* sub = app.add_subcommand(
      "grid",
      "Learn BFAR's (a, b): odometry for every cell of a grid on training sequences, resumable, "
      "in parallel (oneTBB threads, or MPI ranks under mpirun)");
  sub->add_option("datasets", cmd->paths, "Training sequence folders (Oxford, Boreas, MulRan, ...)")
      ->required();
  sub->add_option("--a", cmd->a, "Scales a on the mean noise estimate, comma-separated");
  sub->add_option("--pfa-ub", cmd->pfa_ub,
                  "False-alarm upper bounds, comma-separated, each turned into an a");
  sub->add_option("--b", cmd->b, "Offsets b (domain units), comma-separated");
  sub->add_option("--pfa-convention", cmd->pfa_convention,
                  "--pfa-ub to a: exact ((1 + a/n)^-n) or paper ((1 + a)^-n, a on the mean)")
      ->capture_default_str();
  sub->add_option("--estimator", cmd->estimator, "Noise estimator: ca | go | so | os | tm")
      ->capture_default_str();
  sub->add_option("--train", cmd->train, "Training cells per side (paper: 10, N = 20 in all)")
      ->capture_default_str();
  sub->add_option("--guard", cmd->guard, "Guard cells per side")->capture_default_str();
  sub->add_option("--min-train", cmd->min_train, "Fewest training cells for a cell to be tested");
  sub->add_option("--rank", cmd->rank, "OS: rank k in the full window");
  sub->add_option("--trim", cmd->trim, "TM: cells trimmed from below and above (LO HI)")
      ->expected(2);
  sub->add_option("--domain", cmd->domain, "raw | amplitude | power")->capture_default_str();
  sub->add_option("--min-range", cmd->min_range, "Nearest range tested, metres");
  sub->add_option("--max-range", cmd->max_range, "Farthest range tested, metres");
  sub->add_option("--preset", cmd->preset, "Odometry parameters: cfear1, cfear2 or cfear3")
      ->capture_default_str();
  add_preset_override_options(*sub, cmd->overrides);
  sub->add_option("--backend", cmd->backend, "Detector backend (results do not depend on it)");
  sub->add_option("--metric", cmd->metric,
                  "What picks the best cell: trans (drift %), rot (deg/100 m) or ate (m)")
      ->capture_default_str();
  sub->add_option("--threads", cmd->threads,
                  "Jobs at a time; 0 = BFAR_THREADS or all cores (ignored under MPI)")
      ->capture_default_str();
  sub->add_option("--frames", cmd->frames, "Use only the first N scans of each sequence");
  sub->add_option("--step", cmd->step, "KITTI drift: a segment start every N frames")
      ->capture_default_str();
  sub->add_option("--lengths", cmd->lengths, "KITTI drift: segment lengths in m (default 100..800)")
      ->delimiter(',');
  sub->add_option("--out", cmd->out, "Folder for grid.csv, grid.json and the heat map")
      ->capture_default_str();
  sub->add_flag("--restart", cmd->restart, "Discard the results stored in OUT/grid.csv");
  sub->add_flag("--no-plot", cmd->no_plot, "Do not write the heat map");
  sub->add_flag("--quiet", cmd->quiet, "No progress bar");
  sub->add_flag("--json", cmd->json, "Print the summary as JSON on stdout");
  sub->callback([cmd] { run(*cmd); });
}

}  // namespace bfar::cli
