#pragma once
// Dynamic load balancing of a sweep's episodes over MPI ranks: rank 0 is the master. It keeps the
// journal, runs episodes on its own threads like every rank, and a service loop on its main thread
// answers the other ranks: each worker rank asks for one unit at a time, so a rank that drew long
// episodes simply asks less often. A worker asks for its next unit as soon as it receives one
// (one request in flight per rank), so the round trip to rank 0, and rank 0's journal sync, overlap
// the episode instead of adding to it. Results
// reach the journal in completion order; the final files are written in unit order (sweep_app), so
// they are the same for any number of ranks.
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

#include "rftaxis/experiment/sweep.hpp"

namespace rftaxis::cli::mpi {

enum Tag : int { kRequest = 1, kAssign = 2, kResult = 3 };

/// A worker rank's source: the unit is the answer to the request sent when the previous unit
/// arrived (the first call sends one); a unit is requested ahead only while there was work, so
/// each thread of the rank is told "nothing left" exactly once, as serve() counts. Calls are
/// serialised by a mutex (MPI_THREAD_SERIALIZED).
class RemoteWorkSource : public experiment::SweepWorkSource {
 public:
  RemoteWorkSource() = default;
  RemoteWorkSource(const RemoteWorkSource&) = delete;
  RemoteWorkSource& operator=(const RemoteWorkSource&) = delete;
  std::optional<std::uint64_t> next() override;
  void complete(std::uint64_t unit, const experiment::EpisodeResult& result) override;

 private:
  void request();  ///< sends a request and posts the receive of its answer
  std::mutex mutex_;
  bool in_flight_ = false;
  long long answer_ = -1;
  MPI_Request pending_ = MPI_REQUEST_NULL;
};

/// Rank 0's service loop: hands units of `source` to remote threads and puts their results into
/// it, until each of the `remote_threads` has been told there is nothing left and every unit handed
/// out has come back. `units_by_rank` (size: the world's) counts the results each rank sent.
/// `each_rank_answered` is called once, when every other rank has had an answer to its first
/// request (a unit, or nothing left): rank 0 starts its own threads then, so that a sweep of at
/// least as many units as ranks gives every rank some, however fast its episodes are.
void serve(experiment::SweepWorkSource& source, int remote_threads, std::vector<std::uint64_t>& units_by_rank,
           const std::function<void()>& each_rank_answered);

}  // namespace rftaxis::cli::mpi
