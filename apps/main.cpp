// bfar: the command line. One binary, subcommands; see `bfar --help`.
#include <exception>
#include <iostream>

#include "bfar/apps/commands.hpp"
#include "bfar/core/error.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::Error& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "bfar: " << e.what() << "\n";     // one line, no usage dump
    return e.get_exit_code();
  } catch (const std::exception& e) {
    std::cerr << "bfar: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
