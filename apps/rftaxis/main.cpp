// rftaxis — find a wireless node by the signal strength of its packets.
// See docs/cli.md for every subcommand and flag.
#include <iostream>

#include "commands.hpp"
#include "rftaxis/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rftaxis: gradient-based RSSI taxis for network robotics (Blum & Hafner)"};
  app.require_subcommand(1);
  int exit_code = 0;
  rftaxis::cli::add_demo_command(app, exit_code);
  rftaxis::cli::add_field_command(app, exit_code);
  rftaxis::cli::add_simulate_command(app, exit_code);
  rftaxis::cli::add_gains_command(app, exit_code);
  rftaxis::cli::add_paper_command(app, exit_code);
  rftaxis::cli::add_bench_command(app, exit_code);
  rftaxis::cli::add_rssi_command(app, exit_code);
  rftaxis::cli::add_beacon_command(app, exit_code);
  rftaxis::cli::add_calibrate_command(app, exit_code);
  rftaxis::cli::add_sweep_command(app, exit_code);
  rftaxis::cli::add_locate_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const rftaxis::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const rftaxis::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
