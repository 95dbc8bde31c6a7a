#include "rftaxis/world/grid_edges.hpp"

#include <array>
#include <cstdint>

namespace rftaxis::world {

std::vector<GridEdge> boundary_edges(const OccupancyGrid& grid, const std::function<bool(Occupancy)>& in_region,
                                     bool outside_in_region) {
  const GridGeometry& g = grid.geometry;
  // The predicate sees only three values: evaluate it once for each.
  const std::array<bool, 3> region_of = {in_region(Occupancy::kFree), in_region(Occupancy::kOccupied),
                                         in_region(Occupancy::kUnknown)};
  const auto region = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return outside_in_region;
    return region_of[static_cast<std::size_t>(grid.at({x, y}))];
  };
  const auto world = [&](int x, int y) { return Vec2(g.origin_m + g.resolution_m * Vec2(x, y)); };

  std::vector<GridEdge> edges;
  // side: 0 = no edge; +1 = the region lies on the left of the run walked along +x (horizontal line:
  // the region is above) or +y (vertical line: the region is at smaller x); -1 = on the right.
  const auto emit = [&](int side, const Vec2& start, const Vec2& end) {
    if (side > 0) edges.push_back({start, end});
    if (side < 0) edges.push_back({end, start});
  };
  // Horizontal grid lines y = j, between rows j - 1 and j.
  for (int j = 0; j <= g.height; ++j) {
    int run_side = 0, run_start = 0;
    for (int i = 0; i <= g.width; ++i) {
      int side = 0;
      if (i < g.width) {
        const bool below = region(i, j - 1), above = region(i, j);
        side = below == above ? 0 : (above ? 1 : -1);
      }
      if (side != run_side) {
        emit(run_side, world(run_start, j), world(i, j));
        run_side = side;
        run_start = i;
      }
    }
  }
  // Vertical grid lines x = i, between columns i - 1 and i.
  for (int i = 0; i <= g.width; ++i) {
    int run_side = 0, run_start = 0;
    for (int j = 0; j <= g.height; ++j) {
      int side = 0;
      if (j < g.height) {
        const bool left = region(i - 1, j), right = region(i, j);
        side = left == right ? 0 : (left ? 1 : -1);
      }
      if (side != run_side) {
        emit(run_side, world(i, run_start), world(i, j));
        run_side = side;
        run_start = j;
      }
    }
  }
  return edges;
}

std::vector<GridEdge> obstacle_edges(const OccupancyGrid& grid) {
  return boundary_edges(grid, [](Occupancy o) { return o != Occupancy::kFree; }, true);
}

std::vector<GridEdge> wall_edges(const OccupancyGrid& grid) {
  return boundary_edges(grid, [](Occupancy o) { return o == Occupancy::kOccupied; }, false);
}

}  // namespace rftaxis::world
