#pragma once
// The navigation planner a goto-style algorithm (FDSA, SPSA, RDSA) drives with, as a robot with ROS
// move_base would: a global planner on the inflated costmap takes the robot around obstacles to each
// probe point and iterate, and scores the geodesic (issue 12, "Navigation for goto-style algorithms").
//
// Graph. Nodes are the free cells; moves are 8-connected with orthogonal cost 1 and diagonal cost
// sqrt(2) (cell units); a diagonal move needs both orthogonal neighbours free (no corner cutting), so
// two cells are connected exactly when they are 4-connected.
//
// Planning. plan() is Lazy Theta* (any-angle A*: Nash, Koenig and Tovey, "Lazy Theta*: Any-Angle
// Path Planning and Path Length Analysis in 3D", AAAI 2010) over that graph: a node may take any
// expanded ancestor in line of sight as its parent, so g is a Euclidean polyline length; Euclidean
// heuristic; then one greedy line-of-sight shortcutting pass. Waypoints are cell centres, except the
// exact start and goal. Deterministic: the open list orders by f, then the larger g, then the lower
// cell index; neighbours are visited in a fixed order (E, N, W, S, NE, NW, SW, SE), first best kept.
// Any-angle rather than A* + shortcutting because an 8-connected A* path may hug the wrong side of an
// obstacle (octile ties) where no shortcutting recovers; plain A* + shortcutting exceeded the bound
// below on about 0.5 % of random single-obstacle worlds, by up to 4.6 cells, Lazy Theta* never did.
//
// Line of sight: every cell whose closed square the segment meets (closed supercover) is free, so a
// planned segment does not even touch a blocked cell at a corner. Exception: a grid move (between
// the same or neighbouring cells, both orthogonal neighbours free for a diagonal) is always allowed;
// it stays inside a free 2 x 2 block, so it touches a blocked cell only where an end point already
// lies on that cell's edge. Tested: a box of cells holding the segment that a summed-area table shows
// free clears it at once, otherwise it is halved down to an exact column sweep.
//
// Quality. A path lies in free cells, so it is never shorter than the Euclidean geodesic of the
// free region; it bends at cell centres, each within r sqrt2 / 2 of the corner the geodesic wraps, so
// the best such path is at most n_bends * sqrt2 * r longer (r = resolution). Theta* is not optimal,
// so this is a tested property (hand-made grids, random rectangles), not a theorem. The Dijkstra
// distances obey exact <= d <= (exact + n_bends sqrt2 r) / cos(pi / 8).
//
// Start rule. A robot may drift into the inflation zone: when the start's cell is blocked (or the
// start lies outside the grid), the robot first leaves to the exit cell, the free cell whose centre is
// nearest (Euclidean) to the start, ties to the lowest linear index; everything "reachable from" a
// start means reachable from that cell. Goals are not moved: plan() to a blocked goal is nullopt
// (project it with nearest_reachable() first).
//
// Cost (bench/world_planner_bench.cpp, 600 x 400 cells = 30 m x 20 m at 0.05 m, office of ten rooms
// with 1 m doors, inflated walls): about 4 ms for a plan between random points of the map (one
// core, ~40k expansions when the goal is behind walls), 0.2 ms for a probe move within 1.5 m, under
// a microsecond in the open (direct line of sight); connectivity is precomputed, so an unreachable
// goal costs O(1). Construction about 3 ms; distances_from (a full wavefront) about 35 ms.
//
// Threads. A GridPlanner is immutable after construction; its const methods are safe to call from
// several threads at once (search buffers come from an internal pool under a mutex and are reused,
// so a plan allocates only its result once the pool is warm). One planner can therefore serve every
// episode of a scenario. A copy gets its own pool; a moved-from planner may only be assigned to or
// destroyed.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/world/grid.hpp"

namespace rftaxis::world {

/// The planner's costmap: 1 = blocked, 0 = free. Obstacles are already inflated by the caller (robot
/// radius + safety margin), so a free cell is one the robot's centre may occupy.
struct Costmap {
  GridGeometry geometry;
  std::vector<std::uint8_t> blocked;  ///< geometry.size(), row-major from the bottom row (linear())

  /// Outside the grid counts as blocked.
  bool is_blocked(const CellIndex& c) const { return !geometry.contains(c) || blocked[geometry.linear(c)] != 0; }
};

class GridPlanner {
 public:
  /// Throws rftaxis::Error when the geometry is unusable (resolution <= 0 or not finite, an empty or
  /// too large grid, a non-finite origin) or blocked.size() != geometry.size().
  explicit GridPlanner(Costmap costmap);
  GridPlanner(const GridPlanner& other);
  GridPlanner& operator=(const GridPlanner& other);
  GridPlanner(GridPlanner&&) noexcept;
  GridPlanner& operator=(GridPlanner&&) noexcept;
  ~GridPlanner();

  const Costmap& costmap() const { return costmap_; }
  const GridGeometry& geometry() const { return costmap_.geometry; }

  /// p is inside the grid and its cell is free.
  bool is_free(const Vec2& p) const;
  /// a and b are (finite and) connected through free cells; a blocked a or b means its exit cell.
  bool reachable(const Vec2& a, const Vec2& b) const;

  /// Waypoints from `from` to `to` (first = from, last = to, both exact; at least two points), every
  /// segment in line of sight; nullopt when `to` is outside the grid or blocked, either point is not
  /// finite, or no free path exists. A blocked `from` gives {from, exit cell centre, ...}: only that
  /// first segment may cross blocked cells.
  std::optional<std::vector<Vec2>> plan(const Vec2& from, const Vec2& to) const;

  /// Dijkstra wavefront from the cell of `source` (its exit cell when blocked): the 8-connected
  /// geodesic distance [m] from that cell's centre to every cell centre, indexed by linear();
  /// +inf for blocked and unreachable cells (all +inf for a non-finite source). A distance is
  /// resolution * (n_orthogonal + n_diagonal * sqrt(2)) of the shortest move sequence, computed
  /// from the integer counts, so it is reproducible bit for bit. With `max_m`, the wavefront stops
  /// there: cells farther than max_m are +inf (those within it are exact, as without it).
  std::vector<double> distances_from(const Vec2& source,
                                     double max_m = std::numeric_limits<double>::infinity()) const;

  /// The projection rule for a probe point or iterate: p itself when p's cell is free and reachable
  /// from `from`; otherwise the centre of the free cell reachable from `from` nearest (Euclidean) to
  /// p, ties to the lowest linear index; nullopt when nothing is reachable (or p, from not finite).
  std::optional<Vec2> nearest_reachable(const Vec2& p, const Vec2& from) const;

  /// The length [m] of the shortest obstacle-free way from `from` into the disc of radius_m around
  /// `goal`, the "geodesic" that path and reach ratios are scored against: plan(from, target) cut
  /// at its first point within radius_m of goal, where target = nearest_reachable(goal, from); 0
  /// when from is already within radius_m. nullopt when unreachable (nothing reachable, or the plan
  /// never enters the disc). A blocked `from` counts its exit segment.
  std::optional<double> geodesic_to_disc_m(const Vec2& from, const Vec2& goal, double radius_m) const;

 private:
  struct Scratch;
  class ScratchPool;
  class ScratchLease;

  // Cell ids: "id" = linear() of the grid; "pid" = the same cell in the padded arrays, which add a
  // one-cell blocked border so neighbour steps need no bounds checks.
  std::int32_t pid_of(std::int32_t id) const { return (id / width_ + 1) * stride_ + id % width_ + 1; }
  std::int32_t id_of(std::int32_t pid) const { return (pid / stride_ - 1) * width_ + pid % stride_ - 1; }
  std::optional<std::int32_t> cell_id(const Vec2& p) const;     // the cell holding p, if in the grid
  std::optional<std::int32_t> start_cell(const Vec2& p) const;  // own cell if free, else exit cell
  std::optional<std::int32_t> nearest_cell(const Vec2& p, std::int32_t label) const;  // label -1: any free
  bool line_of_sight(const Vec2& a_cells, const Vec2& b_cells) const;                 // both in cell units
  bool clear_segment(const Vec2& a_cells, const Vec2& b_cells) const;                 // line_of_sight, in the grid
  std::vector<Vec2> search(std::int32_t start, const Vec2& start_cells, std::int32_t goal, const Vec2& goal_cells,
                           Scratch& scratch) const;
  void shortcut(std::vector<Vec2>& path) const;

  Costmap costmap_;
  std::int32_t width_ = 0, stride_ = 0;  ///< grid width; padded width = width + 2
  std::vector<std::int32_t> label_;      ///< by id: 4-connected component of a free cell; -1 blocked
  std::vector<std::uint8_t> pblocked_;   ///< by pid: 1 = blocked (the border too)
  std::vector<std::uint8_t> moves_;      ///< by pid: bit k = move k (kDx, kDy) allowed
  std::vector<std::int32_t> sat_;        ///< summed-area table of pblocked_, (stride + 1) x (rows + 1)
  std::unique_ptr<ScratchPool> pool_;
};

/// Sum of segment lengths [m]; 0 for fewer than two points.
double path_length_m(std::span<const Vec2> path);

}  // namespace rftaxis::world
