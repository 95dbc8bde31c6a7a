#include "rftaxis/world/grid.hpp"

#include <cmath>

namespace rftaxis::world {

CellIndex GridGeometry::cell_of(const Vec2& p) const {
  const Vec2 u = (p - origin_m) / resolution_m;
  return {static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y()))};
}

Vec2 GridGeometry::centre_of(const CellIndex& c) const {
  return origin_m + resolution_m * Vec2(c.x + 0.5, c.y + 0.5);
}

}  // namespace rftaxis::world
