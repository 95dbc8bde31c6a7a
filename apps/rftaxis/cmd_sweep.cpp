// rftaxis sweep SPEC --out DIR: a resumable parameter sweep on this machine's threads
// (docs/sweep.md; under MPI: rftaxis_sweep_mpi, apps/mpi).
#include "commands.hpp"
#include "sweep_app.hpp"

namespace rftaxis::cli {

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<SweepOptions>();
  auto* sub = app.add_subcommand("sweep", "A resumable parameter sweep: episodes over a grid of scenario keys");
  opts->add_to(*sub);
  sub->callback([opts, &exit_code] { exit_code = run_sweep(*opts); });
}

}  // namespace rftaxis::cli
