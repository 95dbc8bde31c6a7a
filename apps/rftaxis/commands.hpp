#pragma once
// The rftaxis CLI: one file per subcommand, each adding itself to the app.
// A subcommand's callback stores its exit status in `exit_code`; errors are thrown and
// mapped in main.cpp (ConfigError / usage -> 2, other rftaxis::Error -> 1).
#include <CLI/CLI.hpp>

namespace rftaxis::cli {

void add_field_command(CLI::App& app, int& exit_code);
void add_rssi_command(CLI::App& app, int& exit_code);
void add_beacon_command(CLI::App& app, int& exit_code);
void add_demo_command(CLI::App& app, int& exit_code);
void add_simulate_command(CLI::App& app, int& exit_code);
void add_gains_command(CLI::App& app, int& exit_code);
void add_paper_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_calibrate_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_locate_command(CLI::App& app, int& exit_code);

}  // namespace rftaxis::cli
