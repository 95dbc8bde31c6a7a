#include "mpi_work_source.hpp"

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "rftaxis/core/error.hpp"

namespace rftaxis::cli::mpi {

void RemoteWorkSource::request() {
  long long ask = -1;
  MPI_Send(&ask, 1, MPI_LONG_LONG, 0, kRequest, MPI_COMM_WORLD);
  MPI_Irecv(&answer_, 1, MPI_LONG_LONG, 0, kAssign, MPI_COMM_WORLD, &pending_);
  in_flight_ = true;
}

std::optional<std::uint64_t> RemoteWorkSource::next() {
  std::lock_guard lock(mutex_);
  if (!in_flight_) request();
  MPI_Wait(&pending_, MPI_STATUS_IGNORE);
  in_flight_ = false;
  const long long unit = answer_;
  if (unit < 0) return std::nullopt;
  request();  // the next unit travels while this one runs
  return static_cast<std::uint64_t>(unit);
}

void RemoteWorkSource::complete(std::uint64_t unit, const experiment::EpisodeResult& result) {
  const std::string line = std::to_string(unit) + " " + experiment::encode_episode(result);
  std::lock_guard lock(mutex_);
  MPI_Send(line.data(), static_cast<int>(line.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
}

void serve(experiment::SweepWorkSource& source, int remote_threads, std::vector<std::uint64_t>& units_by_rank,
           const std::function<void()>& each_rank_answered) {
  int stopped = 0;
  long long outstanding = 0;  // units handed out whose results have not come back
  std::vector<char> buffer;
  std::vector<bool> answered(units_by_rank.size(), false);
  std::size_t waiting = units_by_rank.size() - 1;  // ranks not answered yet (rank 0 is this one)
  if (waiting == 0) each_rank_answered();
  // A worker asks ahead, so "nothing left" can reach it before its last result reaches us.
  while (stopped < remote_threads || outstanding > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      // Poll gently: a blocking receive would spin a core that the episodes need.
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    if (status.MPI_TAG == kRequest) {
      long long unit = 0;
      MPI_Recv(&unit, 1, MPI_LONG_LONG, status.MPI_SOURCE, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const auto next = source.next();
      unit = next ? static_cast<long long>(*next) : -1;
      if (next)
        ++outstanding;
      else
        ++stopped;
      MPI_Send(&unit, 1, MPI_LONG_LONG, status.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
      const auto from = static_cast<std::size_t>(status.MPI_SOURCE);
      if (waiting > 0 && !answered[from]) {
        answered[from] = true;
        if (--waiting == 0) each_rank_answered();
      }
    } else if (status.MPI_TAG == kResult) {
      int count = 0;
      MPI_Get_count(&status, MPI_CHAR, &count);
      buffer.resize(static_cast<std::size_t>(count));
      MPI_Recv(buffer.data(), count, MPI_CHAR, status.MPI_SOURCE, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const std::string line(buffer.begin(), buffer.end());
      const std::size_t space = line.find(' ');
      source.complete(std::stoull(line.substr(0, space)), experiment::decode_episode(line.substr(space + 1)));
      ++units_by_rank[static_cast<std::size_t>(status.MPI_SOURCE)];
      --outstanding;
    } else {
      throw Error("sweep mpi: unexpected message tag " + std::to_string(status.MPI_TAG));
    }
  }
}

}  // namespace rftaxis::cli::mpi
