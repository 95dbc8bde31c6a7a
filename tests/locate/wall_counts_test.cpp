// WallCounter's shadow rasterisation against brute-force segment intersection (radio::crosses) at every
// cell, on random maps: random wall segments and the edges of random occupancy grids (world/grid_edges).
#include "rftaxis/locate/wall_counts.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/world/grid_edges.hpp"

namespace rftaxis::locate {
namespace {

world::GridGeometry test_grid() {
  world::GridGeometry g;
  g.origin_m = Vec2(-1.0, -0.5);
  g.resolution_m = 0.1;
  g.width = 83, g.height = 61;
  return g;
}

void expect_all_cells_match(const WallCounter& counter, const Vec2& source) {
  const auto& g = counter.grid();
  std::vector<std::uint16_t> fast(g.size());
  counter.half_walls_from(source, fast);
  int mismatches = 0;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix)
      if (fast[g.linear({ix, iy})] != counter.half_walls_brute_force(source, g.centre_of({ix, iy}))) ++mismatches;
  EXPECT_EQ(mismatches, 0) << "source (" << source.x() << ", " << source.y() << ")";
}

TEST(WallCounts, RandomSegmentsMatchBruteForceAtEveryCell) {
  Rng rng(20261222);
  for (int map = 0; map < 20; ++map) {
    std::vector<WallSegment> walls;
    const int n = 1 + static_cast<int>(rng.uniform() * 30);
    for (int i = 0; i < n; ++i) {
      const Vec2 a(-1.5 + 10.0 * rng.uniform(), -1.0 + 7.0 * rng.uniform());
      const Vec2 d(-3.0 + 6.0 * rng.uniform(), -3.0 + 6.0 * rng.uniform());
      walls.push_back({a, a + d, rng.uniform() < 0.5 ? 1 : 2});
    }
    const WallCounter counter(test_grid(), walls);
    for (int s = 0; s < 5; ++s)
      expect_all_cells_match(counter, Vec2(-1.0 + 8.3 * rng.uniform(), -0.5 + 6.1 * rng.uniform()));
  }
}

TEST(WallCounts, OccupancyGridEdgesMatchBruteForceAtEveryCell) {
  Rng rng(7);
  for (int map = 0; map < 10; ++map) {
    world::OccupancyGrid occ;
    occ.geometry.origin_m = Vec2(-0.8, -0.4);
    occ.geometry.resolution_m = 0.2;  // coarser than the belief's grid, walls on other lines than its centres
    occ.geometry.width = 40, occ.geometry.height = 30;
    occ.cells.assign(occ.geometry.size(), world::Occupancy::kFree);
    for (auto& c : occ.cells)
      if (rng.uniform() < 0.08) c = world::Occupancy::kOccupied;
    std::vector<WallSegment> walls;
    for (const auto& e : world::wall_edges(occ)) walls.push_back({e.from, e.to, 1});
    ASSERT_FALSE(walls.empty());
    const WallCounter counter(test_grid(), walls);
    for (int s = 0; s < 4; ++s)
      expect_all_cells_match(counter, Vec2(-1.0 + 8.3 * rng.uniform(), -0.5 + 6.1 * rng.uniform()));
  }
}

TEST(WallCounts, SourceOnAWallLineIsCountedCellByCell) {
  // The source lies on the line of the first wall (exactly: both on y = 1): the shadow is degenerate and
  // the counter falls back to testing every cell.
  const std::vector<WallSegment> walls = {{Vec2(0.0, 1.0), Vec2(3.0, 1.0), 2}, {Vec2(1.0, 0.0), Vec2(1.0, 4.0), 2}};
  const WallCounter counter(test_grid(), walls);
  expect_all_cells_match(counter, Vec2(1.5, 1.0));
  expect_all_cells_match(counter, Vec2(5.0, 1.0));
}

TEST(WallCounts, RejectsDegenerateWalls) {
  EXPECT_THROW(WallCounter(test_grid(), {{Vec2(1, 1), Vec2(1, 1), 2}}), Error);
  EXPECT_THROW(WallCounter(test_grid(), {{Vec2(1, 1), Vec2(2, 1), 3}}), Error);
}

}  // namespace
}  // namespace rftaxis::locate
