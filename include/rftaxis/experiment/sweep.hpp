#pragma once
// The sweep engine (docs/sweep.md): runs the episodes of a sweep spec on T threads, pulling work
// units from a SweepWorkSource and handing each result back to it as it finishes. A unit is one
// episode: u = point * runs + episode, run as run_scenario_episode(point scenario, seed, episode),
// so a point's episodes are exactly `simulate`'s for the same scenario and seed. Where the units
// come from is the source's business: a local counter over the units a journal lacks
// (LocalWorkSource), or a master rank handing them out over MPI (apps/mpi), which is why the
// engine knows nothing of processes.
//
// The journal makes a sweep resumable: one line per finished episode, appended and fdatasync'ed
// before the next is taken, each line carrying a SHA-256 prefix of itself, and a header naming the
// spec's identity. Reopened, the journal keeps its valid lines and cuts off a torn or corrupt tail
// (which is then redone); a journal of another spec is refused (ConfigError, exit 2).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/sweep_spec.hpp"

namespace rftaxis::experiment {

/// Hex SHA-256 of bytes (OpenSSL): spec and scenario hashes, journal line checks.
std::string sha256_hex(const std::string& bytes);

/// An EpisodeResult as one line of text (no newline), every double in round-trip precision, and back.
std::string encode_episode(const EpisodeResult& r);
/// Throws Error on a malformed line.
EpisodeResult decode_episode(const std::string& text);

/// Hands out units and takes their results; both calls are thread-safe.
class SweepWorkSource {
 public:
  virtual ~SweepWorkSource() = default;
  /// The next unit to run; nullopt when there is none left for this caller.
  virtual std::optional<std::uint64_t> next() = 0;
  virtual void complete(std::uint64_t unit, const EpisodeResult& result) = 0;
};

/// The journal of one output folder (DIR/journal.txt).
class SweepJournal {
 public:
  /// Opens or creates it for a sweep of `units` units whose identity hashes to `spec_hash`.
  /// Throws ConfigError (key <output>) when the folder holds another sweep's journal. `items` (what
  /// the identity hashes that can change outside the spec: input files, the build) are written
  /// beside a new journal (DIR/identity.txt, one "NAME<tab>VALUE" a line), and a refusal names
  /// each one whose value differs from what that file recorded.
  SweepJournal(const std::filesystem::path& dir, const std::string& spec_hash, std::uint64_t units,
               const std::vector<SweepIdentityItem>& items = {});
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  const std::filesystem::path& file() const { return file_; }
  bool done(std::uint64_t unit) const;
  std::uint64_t done_count() const;
  std::uint64_t units() const { return offsets_.size(); }
  /// Bytes cut off a torn or corrupt tail when it was opened (0: none).
  std::uint64_t discarded_bytes() const { return discarded_; }
  /// Appends one result durably (write + fdatasync); a unit already there is ignored. Thread-safe.
  void append(std::uint64_t unit, const EpisodeResult& result);
  /// Every result, in unit order (reads them back one at a time: memory flat in the units).
  /// Throws Error when a unit is missing.
  void for_each(const std::function<void(std::uint64_t, const EpisodeResult&)>& f) const;

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::vector<std::uint64_t> offsets_;  // byte offset of each unit's line + 1; 0 = not done
  std::uint64_t done_ = 0, size_ = 0, discarded_ = 0;
  mutable std::mutex mutex_;
};

/// Units the journal lacks, handed out in order; results go to the journal.
class LocalWorkSource : public SweepWorkSource {
 public:
  explicit LocalWorkSource(SweepJournal& journal, std::function<void(std::uint64_t)> on_done = {});
  std::optional<std::uint64_t> next() override;
  void complete(std::uint64_t unit, const EpisodeResult& result) override;

 private:
  SweepJournal& journal_;
  std::function<void(std::uint64_t)> on_done_;
  std::mutex mutex_;
  std::uint64_t next_ = 0;
};

/// The sweep's points: their scenarios and floors (built once each, on first use).
class SweepEngine {
 public:
  explicit SweepEngine(SweepSpec spec);
  const SweepSpec& spec() const { return spec_; }
  /// Runs one unit. Thread-safe.
  EpisodeResult run_unit(std::uint64_t unit) const;
  /// Runs units from `source` on `threads` threads until it has none left; rethrows the first
  /// failure (after the other threads stop taking units).
  void run(SweepWorkSource& source, int threads) const;

 private:
  struct Point {
    std::once_flag once;
    Scenario scenario;
    std::shared_ptr<const Floor> floor;
  };
  const Point& point(std::size_t p) const;
  SweepSpec spec_;
  std::unique_ptr<Point[]> points_;
};

}  // namespace rftaxis::experiment
