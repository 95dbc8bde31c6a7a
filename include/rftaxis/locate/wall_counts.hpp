#pragma once
// How many walls the straight ray from a receiver to every cell of a grid crosses: the W of the
// belief's law (locate/belief.hpp), for every node hypothesis at once.
//
// Segment s-p crosses wall a-b exactly when p lies in the wall's shadow seen from s: on the far side of
// the line a-b (or on it) and inside the closed cone from s spanned by a and b. On one grid row
// y = y_c the shadow is an interval of x (a convex set cut by a line), found in closed form from three
// half-planes; the cells whose centres lie in it get the wall's weight through a difference array,
// summed per row at the end. Cost per source O(walls x rows + cells), not O(walls x cells) ray tests.
// Conventions are those of radio::crosses: touching counts, a source on a wall's line does not see it
// (the wall is edge-on). The test compares every cell with radio::crosses on random maps.
//
// Weights are in half walls: a wall of the scenario counts 2, each edge of a run of occupied map cells
// 1 (a ray through a run enters and leaves it: one wall; world/grid_edges.hpp, the simulator's rule).
#include <cstdint>
#include <span>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/world/grid.hpp"

namespace rftaxis::locate {

struct WallSegment {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  int half_walls = 2;  ///< 2: one wall; 1: one edge of a run of occupied map cells
};

class WallCounter {
 public:
  WallCounter() = default;
  /// Throws rftaxis::Error for a non-finite or zero-length segment or a weight outside 1..2.
  WallCounter(world::GridGeometry grid, std::vector<WallSegment> segments);

  /// out[grid.linear(c)] = half walls crossed by source -> centre of c, for every cell (saturates at 65535).
  void half_walls_from(const Vec2& source, std::span<std::uint16_t> out) const;
  /// The same for one segment, by testing every wall (the reference).
  int half_walls_brute_force(const Vec2& source, const Vec2& target) const;

  const world::GridGeometry& grid() const { return grid_; }
  const std::vector<WallSegment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }

 private:
  world::GridGeometry grid_;
  std::vector<WallSegment> segments_;
};

}  // namespace rftaxis::locate
