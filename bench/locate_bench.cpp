// The belief's cost (module locate) at the Kolakowski flat's size: 9 x 7 m at 0.1 m (90 x 70 cells) x 6
// heights. Per bin: the wall counts (shadow rasterisation over the flat map's occupied runs) and the fold
// into the statistics; per posterior: one 4 x 4 Cholesky per hypothesis. Speeds are read as ratios to
// BM_BinNoWalls (the statistics alone) and BM_BinFlatWallsExact (receivers not snapped) in the same run
// (docs/performance.md, "The belief").
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/locate/belief.hpp"
#include "rftaxis/world/grid_edges.hpp"

namespace {

using namespace rftaxis;

world::GridGeometry flat_grid() {
  world::GridGeometry g;
  g.origin_m = Vec2(0, 0);
  g.resolution_m = 0.1;
  g.width = 90, g.height = 70;
  return g;
}

locate::LocateOptions flat_options() {
  locate::LocateOptions o;
  o.heights_m = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5};
  return o;
}

// A flat-like floor plan: outer walls and eight interior wall runs with doors, as occupied map cells (0.05 m).
std::vector<locate::WallSegment> flat_walls() {
  world::OccupancyGrid occ;
  occ.geometry.resolution_m = 0.05;
  occ.geometry.width = 180, occ.geometry.height = 140;
  occ.cells.assign(occ.geometry.size(), world::Occupancy::kFree);
  const auto wall = [&](int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) occ.cells[occ.geometry.linear({x, y})] = world::Occupancy::kOccupied;
  };
  wall(0, 0, 179, 2), wall(0, 137, 179, 139), wall(0, 0, 2, 139), wall(177, 0, 179, 139);
  wall(60, 0, 62, 50), wall(60, 70, 62, 139), wall(120, 0, 122, 90), wall(120, 110, 122, 139);
  wall(0, 80, 40, 82), wall(60, 60, 100, 62), wall(140, 50, 179, 52), wall(20, 20, 30, 30);
  std::vector<locate::WallSegment> walls;
  for (const auto& e : world::wall_edges(occ)) walls.push_back({e.from, e.to, 1});
  return walls;
}

std::vector<locate::Bin> drive(std::size_t n) {
  Rng rng(5);
  std::vector<locate::Bin> bins;
  for (std::size_t i = 0; i < n; ++i) {
    locate::Bin b;
    b.position = Vec3(0.5 + 8.0 * rng.uniform(), 0.5 + 6.0 * rng.uniform(), 0.0);
    b.rssi_dbm = -70.0 + 20.0 * rng.uniform();
    bins.push_back(b);
  }
  return bins;
}

// A drive of 256 bins (a 256 m drive at 1 m per bin), then a fresh belief: the design effect's sum costs
// O(bins so far) per bin, so an endless belief would time a drive no robot makes.
void run_bins(benchmark::State& state, const std::vector<locate::WallSegment>& walls, bool snap = true) {
  const auto bins = drive(256);
  std::size_t k = 0;
  locate::LocateOptions options = flat_options();
  options.snap_receivers = snap;
  auto belief = std::make_unique<locate::Belief>(flat_grid(), walls, 0.0, options);
  for (auto _ : state) {
    belief->add(bins[k++ % bins.size()]);
    if (k % 32 == 0) belief->flush();  // add() folds every 32 bins itself; flush here to time whole batches
    if (k % bins.size() == 0) {
      state.PauseTiming();
      belief = std::make_unique<locate::Belief>(flat_grid(), walls, 0.0, options);
      state.ResumeTiming();
    }
  }
  belief->flush();
  state.SetItemsProcessed(state.iterations());
  state.counters["walls"] = static_cast<double>(walls.size());
  state.counters["hypotheses"] = static_cast<double>(flat_grid().size() * flat_options().heights_m.size());
}

void BM_BinNoWalls(benchmark::State& state) { run_bins(state, {}); }
void BM_BinFlatWalls(benchmark::State& state) { run_bins(state, flat_walls()); }
// Receivers not snapped (LocateOptions::snap_receivers = false): the distance terms computed per bin.
void BM_BinFlatWallsExact(benchmark::State& state) { run_bins(state, flat_walls(), false); }

void BM_WallCounts(benchmark::State& state) {
  const locate::WallCounter counter(flat_grid(), flat_walls());
  std::vector<std::uint16_t> out(flat_grid().size());
  const auto bins = drive(64);
  std::size_t k = 0;
  for (auto _ : state) {
    counter.half_walls_from(bins[k++ % bins.size()].position.head<2>(), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Posterior(benchmark::State& state) {
  locate::Belief belief(flat_grid(), flat_walls(), 0.0, flat_options());
  for (const auto& b : drive(64)) belief.add(b);
  belief.flush();
  for (auto _ : state) benchmark::DoNotOptimize(belief.posterior());
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(flat_grid().size() * flat_options().heights_m.size()));
}

BENCHMARK(BM_BinNoWalls)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BinFlatWalls)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BinFlatWallsExact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WallCounts)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Posterior)->Unit(benchmark::kMillisecond);

}  // namespace
