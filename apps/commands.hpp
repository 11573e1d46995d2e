// The bfar subcommands. Each add_*_command registers its options and a
// callback on `app`; callbacks throw bfar::Error on failure (exit status 1)
// or CLI::Error for a usage error CLI11 cannot see, such as options that do
// not go together (exit status 2); main() prints one line on stderr.
#pragma once

#include <CLI/CLI.hpp>

namespace bfar::cli {

void add_backends_command(CLI::App& app);
void add_pfa_command(CLI::App& app);
void add_detect_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_info_command(CLI::App& app);
void add_odometry_command(CLI::App& app);
void add_show_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_grid_command(CLI::App& app);
void add_experiments_command(CLI::App& app);

}  // namespace bfar::cli
