// libFuzzer target: bytes as a recorded drive (io::parse_survey_csv) fed into the node belief, as
// `rftaxis locate` does: path order (calibrate::make_survey), bins, a belief over the drive's extent
// (plus a metre, at most 40 x 40 cells, two heights, the drive's own bins as walls' endpoints), its
// posterior. Checks: the only exception is ConfigError (or rftaxis::Error for a degenerate floor), and
// a posterior is a probability distribution (finite, non-negative, summing to 1) with a credible region
// inside the grid. Build and run: scripts/fuzz.sh [SECONDS] locate_fuzz. Seeds: tests/data/io/survey/corpus.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/io/survey_csv.hpp"
#include "rftaxis/locate/belief.hpp"

namespace {
void require(bool condition) {
  if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rftaxis;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::SurveyCsv csv;
  try {
    csv = io::parse_survey_csv(text, "fuzz");
  } catch (const ConfigError&) {
    return 0;
  }
  std::vector<calibrate::RawReading> raw;
  for (const auto& r : csv.rows) raw.push_back({r.position, r.node, r.rssi_dbm, r.time_s, r.line});
  const auto survey =
      calibrate::make_survey(raw, csv.has_time, csv.nodes, std::vector<Vec3>(csv.nodes.size(), Vec3::Zero()), "fuzz");
  for (const auto& node : survey.nodes) {
    if (node.readings.empty()) continue;
    std::vector<locate::PathReading> readings;
    Vec2 lo = node.readings.front().position.head<2>(), hi = lo;
    for (const auto& r : node.readings) {
      readings.push_back({r.position, r.rssi_dbm, r.path_m});
      lo = lo.cwiseMin(r.position.head<2>()), hi = hi.cwiseMax(r.position.head<2>());
    }
    world::GridGeometry grid;
    grid.origin_m = lo - Vec2::Constant(1.0);
    const Vec2 extent = hi - lo + Vec2::Constant(2.0);
    grid.resolution_m = std::max({extent.x() / 40.0, extent.y() / 40.0, 0.05});
    grid.width = std::min(40, static_cast<int>(std::ceil(extent.x() / grid.resolution_m)));
    grid.height = std::min(40, static_cast<int>(std::ceil(extent.y() / grid.resolution_m)));
    locate::LocateOptions options;
    options.heights_m = {0.0, 1.5};
    options.bin_m = 0.5;
    std::vector<locate::WallSegment> walls;
    if (readings.size() >= 2 && (readings[0].position - readings[1].position).head<2>().norm() > 0.0)
      walls.push_back({readings[0].position.head<2>(), readings[1].position.head<2>(), 2});
    try {
      locate::Belief belief(grid, walls, readings.front().position.z(), options);
      for (const auto& b : locate::bin_readings(readings, options.bin_m)) belief.add(b);
      const locate::Posterior p = belief.posterior();
      double total = 0.0;
      for (const double v : p.cell_probability) {
        require(std::isfinite(v) && v >= 0.0);
        total += v;
      }
      require(std::abs(total - 1.0) < 1e-9);
      const auto r90 = p.region(0.9);
      require(r90.cells >= 1 && r90.cells <= grid.size());
      require(p.mean_m().allFinite());
    } catch (const ConfigError&) {
    } catch (const Error&) {
    }
  }
  return 0;
}
