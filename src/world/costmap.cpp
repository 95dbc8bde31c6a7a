#include "rftaxis/world/costmap.hpp"

#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::world {

Costmap make_costmap(const FloorPlan& plan, double resolution_m, double inflation_m) {
  if (!(resolution_m > 0.0 && std::isfinite(resolution_m))) throw Error("costmap: resolution must be > 0");
  if (!(inflation_m >= 0.0 && std::isfinite(inflation_m))) throw Error("costmap: inflation must be >= 0");
  const Vec2 lo = plan.bounds_min().head<2>(), hi = plan.bounds_max().head<2>();
  if (!lo.allFinite() || !hi.allFinite()) throw Error("costmap: the floor plan has no x-y bounds");
  Costmap map;
  map.geometry.origin_m = lo;
  map.geometry.resolution_m = resolution_m;
  const double nx = std::ceil((hi.x() - lo.x()) / resolution_m - 1e-9), ny = std::ceil((hi.y() - lo.y()) / resolution_m - 1e-9);
  if (!(nx * ny <= 5e7)) throw Error("costmap: more than 5e7 cells; use a coarser resolution");
  map.geometry.width = std::max(1, static_cast<int>(nx));
  map.geometry.height = std::max(1, static_cast<int>(ny));
  // Clearance in x-y only: every barrier as full height, the bounds as walls.
  const FloorPlan flat(plan.barriers(), Vec3(lo.x(), lo.y(), 0.0), Vec3(hi.x(), hi.y(), 0.0), 2, 0.0);
  map.blocked.assign(map.geometry.size(), 0);
  for (int y = 0; y < map.geometry.height; ++y)
    for (int x = 0; x < map.geometry.width; ++x) {
      const Vec2 c = map.geometry.centre_of({x, y});
      if (flat.clearance_m(Vec3(c.x(), c.y(), 0.0), inflation_m) < inflation_m)
        map.blocked[map.geometry.linear({x, y})] = 1;
    }
  return map;
}

}  // namespace rftaxis::world
