#pragma once
// The effective YAML of a scenario: its document with `--set` overrides applied, as one YAML text
// that parse_scenario reads back to the same scenario (the Python binding's Scenario.to_yaml()).
#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::experiment {

/// `yaml` with `overrides` applied in order (the same machinery as parse_scenario's). Throws
/// ConfigError naming `source` for YAML that does not parse, "--set" for a bad override. Relative
/// file names (world.map, radio.survey) stay as written: relative to the original file's folder.
std::string effective_scenario_yaml(const std::string& yaml, const std::string& source,
                                    const std::vector<Override>& overrides);

}  // namespace rftaxis::experiment
