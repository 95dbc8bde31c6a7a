#pragma once
// The Monte Carlo summary as one JSON object: what `rftaxis simulate --json` prints and what the
// Python binding's simulate() returns (python/, docs/python.md), so both give the same keys and
// the same numbers.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "rftaxis/experiment/monte_carlo.hpp"

namespace rftaxis::experiment {

/// JSON number, or null for +-inf/NaN (an episode that never reached the radius).
nlohmann::json finite_or_null(double v);
/// "fdsa/linear_fit", "spsa", "continuous", ...: the algorithm and, for FDSA, its estimator.
std::string algorithm_label(const Scenario& s);
/// scenario, algorithm, seed, runs, success rate, medians and p90s of errors, ratios, packets, time.
nlohmann::json summary_json(const Scenario& s, std::uint64_t seed, const MonteCarloSummary& m);

}  // namespace rftaxis::experiment
