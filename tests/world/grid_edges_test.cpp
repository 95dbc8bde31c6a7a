// world::boundary_edges / obstacle_edges / wall_edges on hand-made grids.
#include "rftaxis/world/grid_edges.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "rftaxis/radio/walls.hpp"

namespace rftaxis::world {
namespace {

constexpr double kRes = 0.5;

/// A grid from rows of text, top row first: '#' occupied, '.' free, '?' unknown.
OccupancyGrid grid_of(const std::vector<std::string>& rows, Vec2 origin = Vec2(10.0, -2.0)) {
  OccupancyGrid g;
  g.geometry.origin_m = origin;
  g.geometry.resolution_m = kRes;
  g.geometry.height = static_cast<int>(rows.size());
  g.geometry.width = static_cast<int>(rows.front().size());
  g.cells.resize(g.geometry.size());
  for (int r = 0; r < g.geometry.height; ++r)
    for (int x = 0; x < g.geometry.width; ++x) {
      const char c = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      const CellIndex cell{x, g.geometry.height - 1 - r};
      g.cells[g.geometry.linear(cell)] =
          c == '#' ? Occupancy::kOccupied : (c == '?' ? Occupancy::kUnknown : Occupancy::kFree);
    }
  return g;
}

/// World point of grid corner (x, y).
Vec2 corner(const OccupancyGrid& g, double x, double y) {
  return g.geometry.origin_m + g.geometry.resolution_m * Vec2(x, y);
}

double total_length(const std::vector<GridEdge>& edges) {
  double sum = 0;
  for (const auto& e : edges) sum += e.length_m();
  return sum;
}

bool has_edge(const std::vector<GridEdge>& edges, const Vec2& from, const Vec2& to) {
  return std::any_of(edges.begin(), edges.end(), [&](const GridEdge& e) {
    return (e.from - from).norm() < 1e-12 && (e.to - to).norm() < 1e-12;
  });
}

/// Signed area of the closed boundary (shoelace over the edges): region area, holes subtracted.
double enclosed_area(const std::vector<GridEdge>& edges) {
  double twice = 0;
  for (const auto& e : edges) twice += e.from.x() * e.to.y() - e.to.x() * e.from.y();
  return twice / 2;
}

TEST(GridEdges, SingleCellHasFourUnitEdgesCounterClockwise) {
  const auto g = grid_of({"...", ".#.", "..."});
  const auto edges = wall_edges(g);
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_TRUE(has_edge(edges, corner(g, 1, 1), corner(g, 2, 1)));  // bottom, +x
  EXPECT_TRUE(has_edge(edges, corner(g, 2, 1), corner(g, 2, 2)));  // right, +y
  EXPECT_TRUE(has_edge(edges, corner(g, 2, 2), corner(g, 1, 2)));  // top, -x
  EXPECT_TRUE(has_edge(edges, corner(g, 1, 2), corner(g, 1, 1)));  // left, -y
  EXPECT_DOUBLE_EQ(enclosed_area(edges), kRes * kRes);
}

TEST(GridEdges, BarMergesIntoFourEdges) {
  const auto g = grid_of({".....", ".###.", "....."});
  const auto edges = wall_edges(g);
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_TRUE(has_edge(edges, corner(g, 1, 1), corner(g, 4, 1)));
  EXPECT_TRUE(has_edge(edges, corner(g, 4, 2), corner(g, 1, 2)));
  EXPECT_TRUE(has_edge(edges, corner(g, 4, 1), corner(g, 4, 2)));
  EXPECT_TRUE(has_edge(edges, corner(g, 1, 2), corner(g, 1, 1)));
  EXPECT_DOUBLE_EQ(total_length(edges), 8 * kRes);
}

TEST(GridEdges, LShapeHasSixEdgesAndItsPerimeter) {
  const auto g = grid_of({"#..", "#..", "###"});
  const auto edges = wall_edges(g);
  ASSERT_EQ(edges.size(), 6u);
  EXPECT_DOUBLE_EQ(total_length(edges), 12 * kRes);
  EXPECT_DOUBLE_EQ(enclosed_area(edges), 5 * kRes * kRes);
  EXPECT_TRUE(has_edge(edges, corner(g, 0, 0), corner(g, 3, 0)));  // along the grid's own border
  EXPECT_TRUE(has_edge(edges, corner(g, 1, 1), corner(g, 1, 3)));  // inner corner's vertical
}

TEST(GridEdges, HoleGivesAnInnerClockwiseLoop) {
  const auto g = grid_of({".....", ".###.", ".#.#.", ".###.", "....."});
  const auto edges = wall_edges(g);
  ASSERT_EQ(edges.size(), 8u);
  EXPECT_DOUBLE_EQ(total_length(edges), (12 + 4) * kRes);
  EXPECT_DOUBLE_EQ(enclosed_area(edges), 8 * kRes * kRes);
  EXPECT_TRUE(has_edge(edges, corner(g, 2, 2), corner(g, 2, 3)));  // hole's left side, going up: clockwise
  EXPECT_TRUE(has_edge(edges, corner(g, 3, 2), corner(g, 2, 2)));  // hole's bottom, going -x
}

TEST(GridEdges, DiagonalContactSplitsWhereTheSideFlips) {
  const auto g = grid_of({".#", "#."});
  const auto edges = wall_edges(g);
  EXPECT_EQ(edges.size(), 8u);  // two separate unit squares
  EXPECT_DOUBLE_EQ(total_length(edges), 8 * kRes);
  EXPECT_DOUBLE_EQ(enclosed_area(edges), 2 * kRes * kRes);
}

TEST(GridEdges, ObstaclesIncludeUnknownAndTheGridBorder) {
  const auto g = grid_of({"....", ".?..", "...."});
  const auto obstacles = obstacle_edges(g);
  // Outer border (the world beyond is blocked) + the unknown cell.
  ASSERT_EQ(obstacles.size(), 8u);
  EXPECT_DOUBLE_EQ(total_length(obstacles), (2 * (4 + 3) + 4) * kRes);
  EXPECT_TRUE(has_edge(obstacles, corner(g, 4, 0), corner(g, 0, 0)));  // blocked region below: runs -x
  EXPECT_TRUE(has_edge(obstacles, corner(g, 1, 1), corner(g, 2, 1)));  // unknown cell's bottom
  EXPECT_TRUE(wall_edges(g).empty());  // unknown is no radio wall
}

TEST(GridEdges, OccupiedCellsAtTheBorderHaveWallEdgesThereButNoObstacleEdges) {
  const auto g = grid_of({"##", ".."});
  EXPECT_TRUE(has_edge(wall_edges(g), corner(g, 2, 2), corner(g, 0, 2)));
  const auto obstacles = obstacle_edges(g);
  // The free row's boundary: its bottom and sides against the outside, its top against the wall.
  ASSERT_EQ(obstacles.size(), 4u);
  EXPECT_DOUBLE_EQ(total_length(obstacles), 6 * kRes);
  EXPECT_DOUBLE_EQ(enclosed_area(obstacles), -2 * kRes * kRes);  // blocked region = everything but it
}

// Perimeter = number of (region cell, non-region 4-neighbour) pairs, on a pseudo-random grid.
TEST(GridEdges, TotalLengthIsThePerimeterOnARandomGrid) {
  OccupancyGrid g;
  g.geometry.origin_m = Vec2(-3.0, 4.0);
  g.geometry.resolution_m = kRes;
  g.geometry.width = 37;
  g.geometry.height = 23;
  std::uint32_t state = 12345;
  for (std::size_t i = 0; i < g.geometry.size(); ++i) {
    state = state * 1664525u + 1013904223u;  // Numerical Recipes LCG
    g.cells.push_back(static_cast<Occupancy>((state >> 16) % 3));
  }
  for (bool outside : {false, true}) {
    const auto in = [](Occupancy o) { return o == Occupancy::kOccupied; };
    const auto region = [&](int x, int y) { return g.geometry.contains({x, y}) ? in(g.at({x, y})) : outside; };
    int pairs = 0;
    for (int y = 0; y < g.geometry.height; ++y)
      for (int x = 0; x < g.geometry.width; ++x) {
        if (!region(x, y)) continue;
        pairs += !region(x + 1, y) + !region(x - 1, y) + !region(x, y + 1) + !region(x, y - 1);
      }
    if (outside) {  // outside cells along the border count too
      for (int x = 0; x < g.geometry.width; ++x) pairs += !region(x, 0) + !region(x, g.geometry.height - 1);
      for (int y = 0; y < g.geometry.height; ++y) pairs += !region(0, y) + !region(g.geometry.width - 1, y);
    }
    const auto edges = boundary_edges(g, in, outside);
    EXPECT_NEAR(total_length(edges), pairs * kRes, 1e-9) << "outside " << outside;
    int region_cells = 0;
    for (const auto o : g.cells) region_cells += in(o);
    const double area = region_cells * kRes * kRes;
    const double grid_area = static_cast<double>(g.geometry.size()) * kRes * kRes;
    // Outside in the region: the boundary encloses the complement, clockwise.
    EXPECT_NEAR(enclosed_area(edges), outside ? area - grid_area : area, 1e-9);
    for (const auto& e : edges) {
      EXPECT_TRUE(e.from.x() == e.to.x() || e.from.y() == e.to.y());
      EXPECT_GT(e.length_m(), 0.0);
    }
  }
}

// The radio's use: each edge a wall of half the map loss, one loss per run of occupied cells crossed.
TEST(GridEdges, RayCrossesTwoEdgesPerOccupiedRun) {
  const auto g = grid_of({
      "..........",
      ".###..##..",
      ".###..##..",
      "..........",
  }, Vec2::Zero());
  constexpr double kMapLoss = 10.0;
  std::vector<radio::Wall> walls;
  for (const auto& e : wall_edges(g)) walls.push_back({e.from, e.to, kMapLoss / 2});
  const radio::WallMap map(walls);
  const auto at = [&](double x, double y) { return Vec3(kRes * x, kRes * y, 0.0); };
  // Through both blocks along y = 1.3 cells: two runs.
  EXPECT_EQ(map.crossings(at(0.2, 1.3), at(9.8, 1.3)), 4);
  EXPECT_DOUBLE_EQ(map.loss_db(at(0.2, 1.3), at(9.8, 1.3)), 2 * kMapLoss);
  // Across the first block vertically (two cells thick): one run.
  EXPECT_DOUBLE_EQ(map.loss_db(at(2.3, 0.2), at(2.3, 3.8)), kMapLoss);
  // Slanted through the first block only.
  EXPECT_DOUBLE_EQ(map.loss_db(at(0.3, 0.1), at(4.7, 3.9)), kMapLoss);
  // Between the blocks: nothing.
  EXPECT_DOUBLE_EQ(map.loss_db(at(4.5, 0.2), at(5.5, 3.8)), 0.0);
  // From inside a block to outside: half a loss.
  EXPECT_DOUBLE_EQ(map.loss_db(at(2.5, 1.5), at(2.5, 3.8)), kMapLoss / 2);
}

}  // namespace
}  // namespace rftaxis::world
