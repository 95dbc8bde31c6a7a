#pragma once
// The boundary of a region of grid cells as straight segments: every edge between a cell of the
// region and a cell outside it, merged along each grid line into maximal straight runs.
//
// Two uses:
//  - obstacles: obstacle_edges(map) = the boundary of the blocked cells (occupied or unknown; beyond
//    the grid counts as blocked), what a robot's footprint must not cross;
//  - radio walls: wall_edges(map) = the boundary of the occupied cells only (beyond the grid counts
//    as not occupied). Each edge becomes a wall carrying HALF of `world.map_loss_db`: a straight ray
//    that passes through a run of occupied cells enters it through one edge and leaves it through
//    another, so each run it crosses costs one wall loss, however thick the run. A ray that starts or
//    ends inside occupied cells crosses one edge of that run (half a loss). A ray through a cell
//    corner touches two edges of the same run there (the radio counts touching as crossing): still one
//    loss for a single run, but a ray passing exactly through the corner where two runs meet
//    diagonally counts both.
#include <functional>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/world/grid.hpp"

namespace rftaxis::world {

/// A straight piece of a region's boundary, world coordinates [m]. The region lies on the left when
/// going from `from` to `to` (outer boundaries run counter-clockwise, holes clockwise).
struct GridEdge {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  double length_m() const { return (to - from).norm(); }
};

/// The boundary of the cells whose occupancy satisfies in_region; cells beyond the grid belong to the
/// region when outside_in_region. Edges along one grid line merge while the region stays on the same
/// side (a boundary whose side flips, as at a diagonal contact, is split there). Sorted: horizontal
/// runs by row line then x, then vertical runs by column line then y. O(width x height).
std::vector<GridEdge> boundary_edges(const OccupancyGrid& grid, const std::function<bool(Occupancy)>& in_region,
                                     bool outside_in_region);

/// The boundary of the blocked cells (occupied or unknown, beyond the grid blocked): the robot's obstacles.
std::vector<GridEdge> obstacle_edges(const OccupancyGrid& grid);

/// The boundary of the occupied cells (beyond the grid not occupied): the radio's walls, each carrying
/// half of the map's wall loss (see the top of this file).
std::vector<GridEdge> wall_edges(const OccupancyGrid& grid);

}  // namespace rftaxis::world
