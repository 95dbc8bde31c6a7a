// rftaxis_sweep_mpi SPEC --out DIR [--threads T]: `rftaxis sweep` spread over MPI ranks
// (mpirun -np N, or srun under Slurm; docs/sweep.md). Rank 0 journals and writes the final files,
// which are byte for byte those of `rftaxis sweep` with the same spec (provenance.json aside: it
// names this program), for any N and across resumes.
#include <mpi.h>

#include <atomic>
#include <cstdint>
#include <iostream>
#include <thread>
#include <vector>

#include "mpi_work_source.hpp"
#include "rftaxis/core/error.hpp"
#include "sweep_app.hpp"

namespace {

using namespace rftaxis;

// Runs the sweep on this rank; returns the exit status (the same on every rank).
int run_rank(const cli::SweepOptions& o, int rank) {
  // Every rank reads the spec (they must agree on the units); rank 0 alone opens the journal and
  // tells the others whether the output folder can be used.
  int status = 0;
  std::string message;
  std::optional<experiment::SweepSpec> spec;
  try {
    spec = experiment::load_sweep_spec(o.spec_file);
  } catch (const ConfigError& e) {
    status = 2, message = e.what();
  } catch (const std::exception& e) {
    status = 1, message = e.what();
  }
  std::unique_ptr<experiment::SweepJournal> journal;
  if (rank == 0 && status == 0) {
    try {
      journal = cli::open_sweep_journal(*spec, o);
    } catch (const ConfigError& e) {
      status = 2, message = e.what();
    } catch (const std::exception& e) {
      status = 1, message = e.what();
    }
  }
  int worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (worst != 0) {
    if (status != 0 && rank == 0) std::cerr << "error: " << message << "\n";
    return worst;
  }
  int threads = o.threads, total = 0, world = 1;
  MPI_Reduce(&threads, &total, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  const experiment::SweepEngine engine(*spec);
  if (rank == 0) {
    cli::print_sweep_notes(*spec);
    cli::report_opened_journal(*journal, o);
    cli::SweepProgress progress(journal->done_count(), journal->units(), o.quiet);
    std::atomic<std::uint64_t> completed{0};  // by any rank, in this run
    experiment::LocalWorkSource source(*journal, [&](std::uint64_t) {
      ++completed;
      progress.step();
    });
    std::exception_ptr failure;
    std::thread local;
    std::vector<std::uint64_t> units_by_rank(static_cast<std::size_t>(world), 0);
    try {
      cli::mpi::serve(source, total - o.threads, units_by_rank, [&] {
        local = std::thread([&] {
          try {
            engine.run(source, o.threads);
          } catch (...) {
            failure = std::current_exception();
          }
        });
      });
    } catch (const std::exception& e) {  // the journal cannot be written: nothing can go on
      std::cerr << "error: rank 0: " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (local.joinable()) local.join();
    if (failure) std::rethrow_exception(failure);
    // Rank 0's own: every result of this run but those the others sent.
    std::uint64_t remote = 0;
    for (std::size_t r = 1; r < units_by_rank.size(); ++r) remote += units_by_rank[r];
    units_by_rank[0] = completed - remote;
    if (!o.quiet) {
      std::cerr << "sweep: " << world << " MPI rank(s), " << total << " thread(s) in all; episodes run by rank:";
      for (std::size_t r = 0; r < units_by_rank.size(); ++r) std::cerr << (r ? ", " : " ") << r << ": " << units_by_rank[r];
      std::cerr << "\n";
    }
    cli::finalise_sweep(*spec, *journal, o);
  } else {
    cli::mpi::RemoteWorkSource source;
    engine.run(source, o.threads);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (provided < MPI_THREAD_SERIALIZED) {
    if (rank == 0) std::cerr << "error: this MPI does not provide MPI_THREAD_SERIALIZED\n";
    MPI_Finalize();
    return 1;
  }
  CLI::App app{"rftaxis_sweep_mpi: rftaxis sweep over MPI ranks (docs/sweep.md)"};
  cli::SweepOptions options;
  options.program = "rftaxis_sweep_mpi";
  options.add_to(app);
  int rc = 0;
  try {
    app.parse(argc, argv);
    rc = run_rank(options, rank);
  } catch (const CLI::ParseError& e) {
    rc = rank == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 2);
    rc = rc == 0 ? 0 : 2;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 2);
  } catch (const std::exception& e) {
    // A failure after the ranks started working: the others may be waiting on this one.
    std::cerr << "error: rank " << rank << ": " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return rc;
}
