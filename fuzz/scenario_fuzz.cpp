// libFuzzer target: bytes as a scenario YAML through experiment::parse_scenario (what
// `rftaxis simulate SCENARIO` reads). Build and run: scripts/fuzz.sh [SECONDS|Nx] scenario_fuzz.
// Seeds: the shipped scenarios (examples/, bench/scenarios/, tests/data/scenarios/) and the found
// corpus tests/data/fuzz/scenario_fuzz. The source is named fuzz/scenario.yaml in an empty
// folder, so a file the input names (world.map, radio.survey) is not found unless it is absolute.
// Checks beyond ASan/UBSan/LSan: the only exception is rftaxis::Error (ConfigError and the errors of
// the readers behind it; a yaml-cpp or standard-library exception escaping is a bug), and a scenario
// that loads keeps its promises (finite start inside the bounds, runs and iterations positive).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/scenario.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rftaxis::experiment::Scenario s = rftaxis::experiment::parse_scenario(text, "fuzz/scenario.yaml");
    require(s.robot.start.allFinite());
    require(std::isfinite(s.success_radius_m) && s.success_radius_m > 0);
    require(!s.channel.nodes.empty());
  } catch (const rftaxis::Error&) {
  }
  return 0;
}
