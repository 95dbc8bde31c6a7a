#pragma once
// The navigation costmap of a floor plan, as move_base's global costmap inflates a map: a cell is
// blocked when its centre lies within `inflation_m` (the robot's radius plus a margin) of a barrier
// or of the bounds. Every barrier counts as full height (a flying robot navigates around walls as a
// ground robot does). A straight segment through free cells then keeps at least
// inflation_m - resolution_m / sqrt(2) from every barrier: with a margin of at least half a cell's
// diagonal, a planned path never touches an obstacle (up to the drift of the robot's odometry).
#include "rftaxis/world/floor_plan.hpp"
#include "rftaxis/world/grid_planner.hpp"

namespace rftaxis::world {

/// Over the plan's x-y bounds at `resolution_m` (> 0). Throws rftaxis::Error for an unbounded plan
/// or more than 5e7 cells.
Costmap make_costmap(const FloorPlan& plan, double resolution_m, double inflation_m);

}  // namespace rftaxis::world
