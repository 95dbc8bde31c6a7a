// libFuzzer target: bytes as a tidy survey CSV (io::parse_survey_csv) and as a node-position CSV
// (io::parse_node_positions_csv). Build and run: scripts/fuzz.sh [SECONDS] survey_fuzz. Seeds:
// tests/data/io/survey/corpus. Checks beyond "no out-of-bounds read, no leak" (ASan/LSan): the only
// exception is ConfigError, and what comes back keeps the format's promises (finite numbers in
// range, node indices valid, line numbers increasing, no duplicate node/time pair).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>
#include <utility>

#include "rftaxis/core/error.hpp"
#include "rftaxis/io/survey_csv.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto s = rftaxis::io::parse_survey_csv(text, "fuzz");
    require(!s.rows.empty());
    int line = 0;
    std::set<std::pair<std::uint32_t, double>> seen;
    for (const auto& r : s.rows) {
      require(r.node < s.nodes.size());
      require(r.position.allFinite() && r.position.cwiseAbs().maxCoeff() <= 1e6);
      require(std::isfinite(r.rssi_dbm) && r.rssi_dbm >= -200.0 && r.rssi_dbm <= 50.0);
      require(r.line > line);
      line = r.line;
      if (s.has_time) require(seen.emplace(r.node, r.time_s).second);
    }
    for (const auto& n : s.nodes) require(rftaxis::io::valid_node_name(n));
  } catch (const rftaxis::ConfigError&) {
  }
  try {
    const auto nodes = rftaxis::io::parse_node_positions_csv(text, "fuzz");
    require(!nodes.empty());
    for (const auto& n : nodes) require(n.position.allFinite() && rftaxis::io::valid_node_name(n.name));
  } catch (const rftaxis::ConfigError&) {
  }
  return 0;
}
