// bfar experiments [--out DIR] [--threads N] [--frames N] [--quick]: the
// paper's experiments as one command (experiments_plan.hpp: what is run;
// experiments_report.hpp: what is written). The BFAR grid part resumes from
// OUT/grid.csv when interrupted; --restart discards it.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bfar/apps/commands.hpp"
#include "bfar/apps/experiments_lists.hpp"
#include "bfar/apps/experiments_plan.hpp"
#include "bfar/apps/experiments_report.hpp"
#include "bfar/core/error.hpp"

namespace bfar::cli {
namespace {

struct ExperimentsCommand {
  std::string out = "bfar-experiments";
  int threads = 0;
  std::optional<std::size_t> frames;
  bool quick = false, restart = false, quiet = false, no_plot = false;
  std::vector<std::string> scenarios, sequences;
  std::string a, b, cfar_pfa;
  std::vector<int> cfar_train;
  std::vector<double> lengths;
  std::optional<int> step;
  std::string preset;
};

ExperimentsConfig config_of(const ExperimentsCommand& cmd) {
  ExperimentsConfig c = cmd.quick ? ExperimentsConfig::quick() : ExperimentsConfig{};
  c.threads = cmd.threads;
  c.restart = cmd.restart;
  c.plots = !cmd.no_plot;
  if (cmd.frames) c.frames = *cmd.frames;
  if (!cmd.scenarios.empty()) c.scenarios = cmd.scenarios;
  c.sequences = cmd.sequences;
  if (!cmd.a.empty()) c.a = parse_number_list(cmd.a, "--a");
  if (!cmd.b.empty()) c.b = parse_number_list(cmd.b, "--b");
  if (!cmd.cfar_pfa.empty()) c.cfar_pfa = parse_number_list(cmd.cfar_pfa, "--cfar-pfa");
  if (!cmd.cfar_train.empty()) c.cfar_train = cmd.cfar_train;
  if (!cmd.lengths.empty()) c.evaluation.drift.lengths_m = cmd.lengths;
  if (cmd.step) c.evaluation.drift.step = *cmd.step;
  if (!cmd.preset.empty()) c.preset = cmd.preset;
  return c;
}

void run(const ExperimentsCommand& cmd) {
  const ExperimentsConfig config = config_of(cmd);
  const std::filesystem::path out(cmd.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw IoError(out.string(), "cannot create the output folder: " + ec.message());
  ExperimentsData data = prepare_experiments(config, cmd.quiet);
  run_experiments(data, out / "grid.csv", cmd.quiet);
  const ExperimentsSummary summary = write_experiments_report(data, out);
  std::cout << "bfar experiments: " << data.sequences.size() << " sequences, "
            << data.grid->jobs() << " BFAR grid jobs (" << data.grid_outcome.jobs_run
            << " run now) and " << data.runs.size() << " other runs in " << data.wall_s
            << " s on " << data.threads << " worker(s)\n"
            << "learned (all sequences): " << summary.learned << "\n"
            << summary.crossval << "\n"
            << summary.findings << "report: " << (out / "report.md").string() << "\n";
}

}  // namespace

void add_experiments_command(CLI::App& app) {
  auto cmd = std::make_shared<ExperimentsCommand>();
  CLI::App* sub = app.add_subcommand(
      "experiments",
      "The paper's experiments on the built-in simulated sequences: CA-CFAR vs Pfa (Fig. 2), "
      "the BFAR error surface over Pfa_ub x b, metrics vs Pfa_ub, and the cross-validated "
      "comparison of detectors, as CSV + PNG + a Markdown report");
  sub->add_option("--out", cmd->out, "Output folder")->capture_default_str();
  sub->add_option("--threads", cmd->threads, "Workers; 0 = BFAR_THREADS or all cores")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  sub->add_option("--frames", cmd->frames,
                  "Scans per sequence [default: 100; --quick 40]; 0 = all (then pass --lengths, "
                  "e.g. 100,200,300,400)");
  sub->add_flag("--quick", cmd->quick,
                "Small sizes (urban + open, 40 scans, 3 x 3 grid, 3 CA-CFAR runs per sequence)");
  sub->add_option("--scenarios", cmd->scenarios,
                  "Simulated scenarios [default: urban,open,highway]")
      ->delimiter(',');
  sub->add_option("--sequences", cmd->sequences,
                  "Dataset folders to use instead of the simulated scenarios")
      ->delimiter(',');
  sub->add_option("--a", cmd->a, "BFAR grid: scales a [default: the paper's 0,0.1,...,3]");
  sub->add_option("--b", cmd->b, "BFAR grid: offsets b [default: the paper's 5,10,...,60]");
  sub->add_option("--cfar-pfa", cmd->cfar_pfa, "CA-CFAR: Pfa values [default: 1e-1,...,1e-6]");
  sub->add_option("--cfar-train", cmd->cfar_train,
                  "CA-CFAR: training cells per side [default: 5,10,20]")
      ->delimiter(',');
  sub->add_option("--lengths", cmd->lengths, "KITTI drift segment lengths, m [default: 25,50,100]")
      ->delimiter(',');
  sub->add_option("--step", cmd->step, "KITTI drift: a segment start every N frames [default: 4]");
  sub->add_option("--preset", cmd->preset, "Odometry parameters [default: cfear3]");
  sub->add_flag("--restart", cmd->restart, "Recompute the BFAR grid (discard OUT/grid.csv)");
  sub->add_flag("--no-plot", cmd->no_plot, "Write the CSVs and the report, not the figures");
  sub->add_flag("--quiet", cmd->quiet, "No progress bar");
  sub->callback([cmd] { run(*cmd); });
}

}  // namespace bfar::cli
