// bfar simulate --out DIR: a synthetic Oxford-format sequence (sim/). Every
// option is checked before anything is created; the folder is built beside
// DIR and renamed into place, so a failure leaves DIR as it was.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bfar/apps/cli_errors.hpp"
#include "bfar/apps/commands.hpp"
#include "bfar/core/threads.hpp"
#include "bfar/core/error.hpp"
#include "bfar/sim/sequence_writer.hpp"
#include "bfar/sim/simulator.hpp"

namespace bfar::cli {
namespace {

struct SimulateCommand {
  std::string out;
  std::string scenario = "urban";
  std::optional<std::size_t> frames;
  std::optional<double> length_m;
  std::uint64_t seed = 1;
  std::optional<double> speed;
  int threads = 0;
  bool force = false;
  bool json = false;
};

// Library field names -> the options that set them.
const FieldOptions kOptions{{"scenario", "--scenario"},
                            {"frames", "--frames"},
                            {"length_m", "--length-m"},
                            {"speed_mps", "--speed"},
                            {"threads", "--threads"}};

void run_simulate(const SimulateCommand& o) {
  sim::SimulatorConfig config;
  std::optional<sim::Simulator> simulator;
  with_options(kOptions, [&] {
    config.scenario = sim::parse_scenario(o.scenario);
    config.seed = o.seed;
    if (o.frames) config.frames = *o.frames;
    config.length_m = o.length_m;
    config.speed_mps = o.speed;
    if (o.threads != 0) resolve_thread_count(o.threads);  // a bad count fails before any work
    simulator.emplace(config);
  });
  sim::WriteOptions options;
  options.threads = o.threads;
  options.force = o.force;
  sim::WriteSummary summary;
  try {
    summary = sim::write_oxford_sequence(*simulator, o.out, options);
  } catch (const IoError& e) {
    if (e.problem().find("not empty") == std::string::npos) throw;
    throw IoError(e.path(), "exists and is not empty (use --force to replace it)");
  }

  if (o.json) {
    nlohmann::json j{{"out", o.out},
                     {"scenario", o.scenario},
                     {"frames", summary.frames},
                     {"length_m", summary.length_m},
                     {"duration_s", summary.duration_s},
                     {"seed", o.seed},
                     {"speed_mps", simulator->speed_mps()},
                     {"threads", summary.threads},
                     {"seconds", summary.seconds},
                     {"scans_per_s", summary.scans_per_s}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << std::fixed << std::setprecision(1) << "simulate: " << o.scenario << ", "
            << summary.frames << " frames, " << summary.length_m << " m in " << summary.duration_s
            << " s at " << simulator->speed_mps() << " m/s -> " << o.out << " ("
            << std::setprecision(2) << summary.seconds << " s, " << std::setprecision(1)
            << summary.scans_per_s << " scans/s on " << summary.threads << " threads)\n";
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateCommand>();
  auto* cmd = app.add_subcommand(
      "simulate", "Write a simulated spinning-radar sequence as an Oxford-format folder");
  cmd->add_option("--out", o->out, "Output folder (created; must be absent or empty)")->required();
  cmd->add_option("--scenario", o->scenario, "urban | highway | open | tunnel")
      ->capture_default_str();
  auto* frames = cmd->add_option("--frames", o->frames, "Number of scans [default: 100]");
  auto* length = cmd->add_option("--length-m", o->length_m,
                                 "Path length instead of --frames: the fewest scans whose "
                                 "sweeps drive at least this far (stops included)");
  frames->excludes(length);
  cmd->add_option("--seed", o->seed, "Random seed (same seed, same files)")->capture_default_str();
  cmd->add_option("--speed", o->speed, "Cruise speed in m/s [default: per scenario]");
  cmd->add_option("--threads", o->threads, "Threads [default: 0 = BFAR_THREADS or all cores]");
  cmd->add_flag("--force", o->force, "Replace a non-empty output folder");
  cmd->add_flag("--json", o->json, "Print a JSON summary");
  cmd->callback([o] { run_simulate(*o); });
}

}  // namespace bfar::cli
