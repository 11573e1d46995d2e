// bfar: the command line. One binary, subcommands; see `bfar --help`.
//
// Exit status: 0 success (and --help, --version, a bare `bfar`, which prints
// the help); 2 a usage error (an unknown command or option, a missing or
// malformed argument: what CLI11 rejects while parsing); 1 a failure while
// running (a bfar error: bad configuration value, unreadable input, backend
// not available...); 130 stopped by Ctrl-C after writing the partial results
// (apps/interrupt.hpp). Every error is one line on stderr.
#include <exception>
#include <iostream>
#include <string>

#include "bfar/apps/commands.hpp"
#include "bfar/apps/interrupt.hpp"
#include "bfar/core/error.hpp"

namespace {

constexpr int kFailure = 1;
constexpr int kUsageError = 2;

/// The subcommand named `name`, if any.
const CLI::App* find_command(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    if (sub->check_name(name)) return sub;
  return nullptr;
}

/// "backends, pfa, detect, ...", in registration order.
std::string command_names(const CLI::App& app) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + sub->get_name();
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bfar: bounded false-alarm-rate detection for spinning radar scans"};
  app.set_version_flag("--version", std::string("bfar ") + BFAR_VERSION);
  app.require_subcommand(1);
  bfar::cli::add_backends_command(app);
  bfar::cli::add_pfa_command(app);
  bfar::cli::add_detect_command(app);
  bfar::cli::add_demo_command(app);
  bfar::cli::add_bench_command(app);
  bfar::cli::add_eval_command(app);
  bfar::cli::add_info_command(app);
  bfar::cli::add_odometry_command(app);
  bfar::cli::add_show_command(app);
  bfar::cli::add_simulate_command(app);
  bfar::cli::add_grid_command(app);
  bfar::cli::add_experiments_command(app);
  if (argc < 2) {  // nothing asked: say what there is, as --help does
    app.name(argv[0]);
    std::cout << app.help();
    return 0;
  }
  // CLI11 would call a misspelt command an unexpected argument; name it and the commands.
  if (const std::string first = argv[1]; first.rfind('-', 0) != 0 && !find_command(app, first)) {
    std::cerr << "bfar: unknown command '" << first << "'; commands: " << command_names(app)
              << " (see bfar --help)\n";
    return kUsageError;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Error& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "bfar: " << e.what() << "\n";     // one line, no usage dump
    return kUsageError;
  } catch (const bfar::cli::Interrupted& e) {
    std::cerr << "bfar: " << e.what() << "\n";
    return bfar::cli::kInterruptedStatus;
  } catch (const std::exception& e) {
    std::cerr << "bfar: " << e.what() << "\n";
    return kFailure;
  }
  return 0;
}
