#pragma once
// Grids over the floor: the geometry shared by occupancy maps (ROS map_server images, io/map_file)
// and the navigation planner's costmap (world/grid_planner). Cell (ix, iy) covers
// [origin + (ix, iy) * resolution, origin + (ix + 1, iy + 1) * resolution); iy grows with y (up),
// so row 0 is the bottom of the map (an image's top row is the map's last row, as in map_server).
#include <cstdint>
#include <optional>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::world {

struct CellIndex {
  int x = 0, y = 0;
  friend bool operator==(const CellIndex&, const CellIndex&) = default;
};

struct GridGeometry {
  Vec2 origin_m = Vec2::Zero();  ///< world position of cell (0, 0)'s lower-left corner [m]
  double resolution_m = 0.05;    ///< cell edge [m], > 0
  int width = 0, height = 0;     ///< cells along x and y

  bool contains(const CellIndex& c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  /// The cell holding p (may lie outside the grid: check contains()).
  CellIndex cell_of(const Vec2& p) const;
  Vec2 centre_of(const CellIndex& c) const;
  std::size_t linear(const CellIndex& c) const {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c.x);
  }
  std::size_t size() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  Vec2 max_m() const { return origin_m + resolution_m * Vec2(width, height); }
};

/// What a map says of a cell (map_server's trinary interpretation).
enum class Occupancy : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

/// An occupancy map as read from a map_server YAML + image (io::read_map_file).
struct OccupancyGrid {
  GridGeometry geometry;
  std::vector<Occupancy> cells;  ///< geometry.size(), row-major from the bottom row (linear())

  Occupancy at(const CellIndex& c) const { return cells[geometry.linear(c)]; }
  /// Occupied or unknown: a robot may not enter it. Outside the grid counts as blocked.
  bool blocks(const CellIndex& c) const { return !geometry.contains(c) || at(c) != Occupancy::kFree; }
};

}  // namespace rftaxis::world
