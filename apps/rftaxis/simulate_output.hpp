#pragma once
// Output formats of `simulate` (and `bench`): the table, the JSON object, per-episode CSV, traces.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/summary_json.hpp"

namespace rftaxis::cli {

// The JSON summary lives in the library (the Python binding returns the same object).
using experiment::algorithm_label;
using experiment::finite_or_null;
using experiment::summary_json;
void print_summary_table(std::ostream& out, const experiment::Scenario& s, std::uint64_t seed,
                         const experiment::MonteCarloSummary& m);
void write_episode_header(std::ostream& out);
void write_episode_row(std::ostream& out, const experiment::EpisodeResult& r);
void write_trace_csv(const std::string& file, const experiment::Scenario& s, const experiment::Trace& trace);

}  // namespace rftaxis::cli
