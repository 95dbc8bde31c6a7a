#pragma once
// --scenario FILE and --set key.path=value, shared by every subcommand that reads a scenario.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::cli {

struct ScenarioOptions {
  std::string file;               ///< empty = built-in default
  std::vector<std::string> sets;  ///< key.path=value

  void add_to(CLI::App& sub);
  experiment::Scenario load() const;  ///< Throws ConfigError (exit 2).
};

/// Prints "note: ..." for each of the scenario's load notes (Scenario::notes: a node the survey
/// lacks) and each scenario key the chosen algorithm ignores.
void print_ignored_notes(const experiment::Scenario& s);

}  // namespace rftaxis::cli
