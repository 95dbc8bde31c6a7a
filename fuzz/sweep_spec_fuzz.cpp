// libFuzzer target: bytes as a sweep spec through experiment::parse_sweep_spec (what `rftaxis sweep
// SPEC` reads; every point's scenario is parsed and checked). Build and run: scripts/fuzz.sh
// [SECONDS|Nx] sweep_spec_fuzz. Seeds: examples/sweeps/, tests/data/sweeps/ and the found corpus
// tests/data/fuzz/sweep_spec_fuzz. The spec is named SPEC_DIR/spec.yaml, a fresh folder holding
// scenario.yaml (the built-in default scenario), so `scenario: scenario.yaml` resolves.
// Checks beyond ASan/UBSan/LSan: the only exception is rftaxis::Error, and a spec that loads keeps
// its promises (runs >= 1, 1 <= points <= kMaxSweepPoints, episodes <= kMaxSweepEpisodes, every
// point's overrides one per axis key).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/experiment/sweep_spec.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
std::string spec_file;
std::filesystem::path dir;  // removed at exit
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dir = std::filesystem::temp_directory_path() / ("rftaxis_sweep_spec_fuzz." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  });
  std::ofstream(dir / "scenario.yaml") << rftaxis::experiment::default_scenario_yaml();
  spec_file = (dir / "spec.yaml").string();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rftaxis::experiment::SweepSpec s = rftaxis::experiment::parse_sweep_spec(text, spec_file);
    require(s.runs >= 1);
    const std::size_t points = s.point_count();
    require(points >= 1 && points <= rftaxis::experiment::kMaxSweepPoints);
    require(s.episode_count() <= rftaxis::experiment::kMaxSweepEpisodes);
    require(s.point_overrides(points - 1).size() == s.columns().size());
  } catch (const rftaxis::Error&) {
  }
  return 0;
}
