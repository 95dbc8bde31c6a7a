#pragma once
// Dynamic load balancing of a sweep's episodes over MPI ranks: rank 0 is the master. It keeps the
// journal, runs episodes on its own threads like every rank, and a service loop on its main thread
// answers the other ranks: each worker thread asks for one unit at a time and sends back its
// result before asking again, so a rank that drew long episodes simply asks less often. Results
// reach the journal in completion order; the final files are written in unit order (sweep_app), so
// they are the same for any number of ranks.
#include <mpi.h>

#include <mutex>

#include "rftaxis/experiment/sweep.hpp"

namespace rftaxis::cli::mpi {

enum Tag : int { kRequest = 1, kAssign = 2, kResult = 3 };

/// A worker rank's source: every call is one round trip to rank 0 (calls serialised by a mutex,
/// MPI_THREAD_SERIALIZED).
class RemoteWorkSource : public experiment::SweepWorkSource {
 public:
  std::optional<std::uint64_t> next() override;
  void complete(std::uint64_t unit, const experiment::EpisodeResult& result) override;

 private:
  std::mutex mutex_;
};

/// Rank 0's service loop: hands units of `source` to remote threads and puts their results into
/// it, until each of the `remote_threads` has been told there is nothing left.
void serve(experiment::SweepWorkSource& source, int remote_threads);

}  // namespace rftaxis::cli::mpi
