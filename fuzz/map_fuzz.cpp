// libFuzzer target: one map image (PGM or PNG) through io::parse_map_image, in each mode.
// Build and run: scripts/fuzz.sh [SECONDS] map_fuzz. Seeds: tests/data/io/maps/corpus.
// Checks beyond "no out-of-bounds read, no leak" (ASan/LSan): the only exception is ConfigError,
// a grid comes back whole, and modes agree where map_server's rules say they must.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "rftaxis/core/error.hpp"
#include "rftaxis/io/map_file.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using rftaxis::io::MapMode;
  using rftaxis::world::Occupancy;
  const std::span<const std::uint8_t> bytes(data, size);
  rftaxis::io::MapImageOptions options;
  options.max_cells = std::size_t{1} << 20;  // keeps each run fast; the cap itself is exercised
  rftaxis::world::OccupancyGrid trinary, scale;
  try {
    trinary = rftaxis::io::parse_map_image(bytes, options, "fuzz");
  } catch (const rftaxis::ConfigError&) {
    return 0;  // anything else escapes and libFuzzer reports it
  }
  const auto& g = trinary.geometry;
  require(g.width > 0 && g.height > 0);
  require(g.size() <= options.max_cells && trinary.cells.size() == g.size());
  for (const Occupancy o : trinary.cells) require(o == Occupancy::kFree || o == Occupancy::kOccupied || o == Occupancy::kUnknown);

  // The same bytes decode in every mode (a mode changes the pixel rule, never the decoding).
  options.mode = MapMode::kScale;
  scale = rftaxis::io::parse_map_image(bytes, options, "fuzz");
  require(scale.cells.size() == trinary.cells.size());
  options.mode = MapMode::kRaw;
  require(rftaxis::io::parse_map_image(bytes, options, "fuzz").cells.size() == trinary.cells.size());
  // A PGM has no alpha: scale mode then differs from trinary only in the graded band (unknown in both).
  if (size >= 2 && data[0] == 'P') require(scale.cells == trinary.cells);
  return 0;
}
