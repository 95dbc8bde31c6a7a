#include "scenario_options.hpp"

#include <iostream>

namespace rftaxis::cli {

void ScenarioOptions::add_to(CLI::App& sub) {
  sub.add_option("--scenario", file, "Scenario YAML (default: the built-in office scenario)");
  sub.add_option("--set", sets, "Override a scenario key, e.g. --set radio.noise_sigma_db=3 (repeatable)");
}

experiment::Scenario ScenarioOptions::load() const {
  std::vector<experiment::Override> overrides;
  for (const auto& s : sets) overrides.push_back(experiment::parse_override(s));
  return file.empty() ? experiment::default_scenario(overrides) : experiment::load_scenario(file, overrides);
}

void print_ignored_notes(const experiment::Scenario& s) {
  for (const auto& note : s.notes) std::cerr << "note: " << note << "\n";
  for (const auto& key : s.taxis.ignored)
    std::cerr << "note: " << key << " is ignored by taxis.algorithm=" << experiment::to_string(s.taxis.algorithm)
              << "\n";
}

}  // namespace rftaxis::cli
