#pragma once
// `rftaxis sweep` (docs/sweep.md), shared by the CLI and the MPI driver (apps/mpi): the options,
// the journal, and the final files written once every episode is in.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "rftaxis/experiment/sweep.hpp"

namespace rftaxis::cli {

struct SweepOptions {
  std::string spec_file, out_dir;
  int threads = 1;
  bool quiet = false, no_figures = false;
  std::string program = "rftaxis sweep";  ///< names the command in provenance.json

  void add_to(CLI::App& app);
  /// The command, as provenance.json records it: program, spec, --out, --threads and flags.
  std::string command_line() const;
};

/// The spec's identity hash: what a journal is checked against (the spec's identity and the build's
/// version and `git describe`).
std::string sweep_identity_hash(const experiment::SweepSpec& spec);
/// What that hash covers that can change outside the spec, by name: the build, the base scenario
/// and every file the points read (a refusal to resume names the one that changed).
std::vector<experiment::SweepIdentityItem> sweep_identity_items(const experiment::SweepSpec& spec);
/// The output folder's journal for this spec (its hash, units and items).
std::unique_ptr<experiment::SweepJournal> open_sweep_journal(const experiment::SweepSpec& spec, const SweepOptions& o);

/// Writes the final files into out_dir from a complete journal, each through a temporary file and a
/// rename: episodes.csv (one row per episode, in point/episode order), summary.json and summary.csv
/// (per point, with intervals), provenance.json and the figures (unless no_figures).
void finalise_sweep(const experiment::SweepSpec& spec, const experiment::SweepJournal& journal, const SweepOptions& o);
/// "note: KEY is ignored by taxis.algorithm=ALG [(at N of M points)]" for each of the spec's notes,
/// as `simulate` prints them (rftaxis sweep; rftaxis_sweep_mpi on rank 0).
void print_sweep_notes(const experiment::SweepSpec& spec);
/// The notes on a journal just opened (unless --quiet): a torn last line cut off, a resume.
/// `rftaxis sweep` and rftaxis_sweep_mpi (rank 0) print the same.
void report_opened_journal(const experiment::SweepJournal& journal, const SweepOptions& o);

/// A progress line on stderr every few episodes.
class SweepProgress {
 public:
  SweepProgress(std::uint64_t done, std::uint64_t total, bool quiet) : done_(done), total_(total), quiet_(quiet) {}
  void step();

 private:
  std::mutex mutex_;
  std::uint64_t done_, total_;
  bool quiet_;
};

/// The single-process sweep: run what the journal lacks on o.threads threads, then finalise.
int run_sweep(const SweepOptions& o);

}  // namespace rftaxis::cli
