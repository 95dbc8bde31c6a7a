#pragma once
// An independent check of true trajectories against what blocks a robot (issue 12): the exact
// distance from every straight piece of a path to every blocking barrier, blocked map cell and
// bound, written here from first principles rather than through world::FloorPlan, so that a test
// of the simulator's contact, the planner or a controller does not grade itself.
//
// Geometry (docs/models.md, "Obstacles"): the robot's centre may not come within r of a barrier
// segment (2D), of a panel over [z_min, z_max] (3D: horizontally within r while the centre's
// height is within (z_min - r, z_max + r)), of a blocked cell's closed square, or of the bounds.
// A segment's distance to a segment is the least of its four endpoint-to-segment distances
// unless the two cross (then 0); to a square, 0 when it meets the square (Liang-Barsky), else the
// least distance to its four edges.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/world/floor_plan.hpp"

namespace rftaxis::testing {

inline double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

inline double segment_segment_distance(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const double d1 = cross2(p1 - p0, q0 - p0), d2 = cross2(p1 - p0, q1 - p0);
  const double d3 = cross2(q1 - q0, p0 - q0), d4 = cross2(q1 - q0, p1 - q0);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
  return std::min({point_segment_distance(p0, q0, q1), point_segment_distance(p1, q0, q1),
                   point_segment_distance(q0, p0, p1), point_segment_distance(q1, p0, p1)});
}

/// Horizontal distance from the part of segment a-b whose height lies within (z_lo, z_hi) to the
/// segment from-to; +inf when no part of a-b is at such a height. 2D: z_lo = -inf, z_hi = +inf.
inline double segment_slab_distance(const Vec3& a, const Vec3& b, const Vec2& from, const Vec2& to, double z_lo,
                                    double z_hi) {
  double t0 = 0.0, t1 = 1.0;
  const double dz = b.z() - a.z();
  if (std::isfinite(z_lo) || std::isfinite(z_hi)) {
    if (dz == 0.0) {
      if (!(a.z() > z_lo && a.z() < z_hi)) return std::numeric_limits<double>::infinity();
    } else {
      double ta = (z_lo - a.z()) / dz, tb = (z_hi - a.z()) / dz;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      if (!(t0 < t1)) return std::numeric_limits<double>::infinity();
    }
  }
  const Vec3 p = a + t0 * (b - a), q = a + t1 * (b - a);
  return segment_segment_distance(p.head<2>(), q.head<2>(), from, to);
}

/// Distance from segment p-q to the closed axis-aligned square [lo, hi] (0 when it meets it).
inline double segment_box_distance(const Vec2& p, const Vec2& q, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = q - p;
  bool meets = true;
  for (int axis = 0; axis < 2 && meets; ++axis) {
    if (d[axis] == 0.0) {
      meets = p[axis] >= lo[axis] && p[axis] <= hi[axis];
      continue;
    }
    double ta = (lo[axis] - p[axis]) / d[axis], tb = (hi[axis] - p[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    meets = t0 <= t1;
  }
  if (meets) return 0.0;
  const Vec2 c01(lo.x(), hi.y()), c10(hi.x(), lo.y());
  return std::min({segment_segment_distance(p, q, lo, c10), segment_segment_distance(p, q, c10, hi),
                   segment_segment_distance(p, q, hi, c01), segment_segment_distance(p, q, c01, lo)});
}

/// What blocks the robot, stated independently of world::FloorPlan.
struct Obstacles {
  std::vector<world::Barrier> barriers;    ///< 2D: z range infinite
  std::vector<std::pair<Vec2, Vec2>> boxes;  ///< blocked cells, as closed squares (lo, hi)
  Vec3 bounds_min = Vec3::Zero(), bounds_max = Vec3::Zero();
  int dimensions = 2;
  double radius_m = 0.0;
};

/// The worst clearance deficit of a path: min over its segments and every obstacle of
/// (distance - radius_m); positive when the robot's disc kept clear of everything. `where` (if
/// given) receives the index of the segment's end point where the minimum occurs.
inline double worst_clearance_margin(const Obstacles& o, const std::vector<Vec3>& path, std::size_t* where = nullptr) {
  double worst = std::numeric_limits<double>::infinity();
  const double r = o.radius_m;
  auto note = [&](double margin, std::size_t i) {
    if (margin < worst) {
      worst = margin;
      if (where) *where = i;
    }
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    // Bounds: the box is convex, so the end points decide.
    for (int axis = 0; axis < o.dimensions; ++axis)
      note(std::min(path[i][axis] - o.bounds_min[axis], o.bounds_max[axis] - path[i][axis]) - r, i);
    if (i == 0) continue;
    const Vec3& a = path[i - 1];
    const Vec3& b = path[i];
    for (const auto& w : o.barriers) {
      // The slab shrunk by the same 1e-6 m the callers allow on distances (rounding at the skin).
      const double lo = o.dimensions == 3 ? w.z_min_m - r + 1e-6 : -std::numeric_limits<double>::infinity();
      const double hi = o.dimensions == 3 ? w.z_max_m + r - 1e-6 : std::numeric_limits<double>::infinity();
      note(segment_slab_distance(a, b, w.from, w.to, lo, hi) - r, i);
    }
    for (const auto& box : o.boxes) note(segment_box_distance(a.head<2>(), b.head<2>(), box.first, box.second) - r, i);
  }
  return worst;
}

}  // namespace rftaxis::testing
