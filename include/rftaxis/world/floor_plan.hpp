#pragma once
// What blocks a robot: barriers (wall segments, the boundary edges of a map's blocked cells) and
// the world's bounds, met by a robot whose footprint is a disc of radius r (docs/models.md,
// "Obstacles").
//
// Geometry. A barrier is a segment in the x-y plane, extruded in 3D over [z_min_m, z_max_m] (a wall
// panel). The robot's centre may not come within r of a barrier: the forbidden set of one barrier
// is its capsule (the segment dilated by r) in x-y, over [z_min - r, z_max + r] in z (in 3D the
// footprint is a vertical cylinder of radius and half-height r, so a flying robot clears a panel's
// top by r). The bounds keep the centre within [min + r, max - r] on every axis of the world's
// dimension (in 3D the floor and ceiling are bounds like the side walls).
//
// sweep(p, d) moves the disc along the straight segment p -> p + d and returns the first contact:
// the fraction of d achieved, and the contact normal (unit, pointing from the obstacle to the
// robot). It is exact, however long the move (no tunnelling): the first entry time of the ray into
// each capsule / slab is solved in closed form. A robot stops `skin_m` short of contact, so the
// next move starts outside every forbidden set; a move that leaves a contact is not blocked.
// Barriers are bucketed in a uniform grid; a sweep visits the buckets its swept box overlaps.
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::world {

struct Barrier {
  Vec2 from = Vec2::Zero();
  Vec2 to = Vec2::Zero();
  double z_min_m = -std::numeric_limits<double>::infinity();
  double z_max_m = std::numeric_limits<double>::infinity();
};

/// The result of a swept move.
struct Contact {
  bool blocked = false;         ///< the disc met an obstacle before the end of the move
  double fraction = 1.0;        ///< of the displacement achieved (stopped skin_m short of contact)
  Vec3 normal = Vec3::Zero();   ///< blocked: unit, from the obstacle toward the robot
};

/// An immutable floor plan. const methods are thread-safe.
class FloorPlan {
 public:
  /// No barriers, unbounded: nothing blocks.
  FloorPlan() = default;
  /// dimensions 2 or 3; bounds on the world's axes (z ignored in 2D); radius_m >= 0 the robot's.
  /// Throws rftaxis::Error for a non-finite barrier or bounds narrower than the robot.
  FloorPlan(std::vector<Barrier> barriers, const Vec3& bounds_min, const Vec3& bounds_max, int dimensions,
            double radius_m);

  /// The first contact of the disc moving from `from` by `displacement` (see the header comment).
  Contact sweep(const Vec3& from, const Vec3& displacement) const;
  /// Clearance of a centre at p: the distance to the nearest barrier (horizontal, over those whose
  /// z range dilated by r holds p.z) or bound. Exact when it is at most reach_m; otherwise some
  /// value above reach_m (only barriers that near are looked at).
  double clearance_m(const Vec3& p, double reach_m) const;
  /// The disc at p touches no barrier and lies within the bounds (clearance >= radius).
  bool free(const Vec3& p) const { return clearance_m(p, radius_m_) >= radius_m_; }
  /// Barriers the segment a-b properly crosses (passing from one side to the other; in 3D at a
  /// height within the panel): a check on trajectories, independent of the disc.
  int crossings(const Vec3& a, const Vec3& b) const;

  const std::vector<Barrier>& barriers() const { return barriers_; }
  bool has_barriers() const { return !barriers_.empty(); }
  double radius_m() const { return radius_m_; }
  int dimensions() const { return dims_; }
  const Vec3& bounds_min() const { return min_; }
  const Vec3& bounds_max() const { return max_; }
  /// How far short of contact a move stops [m].
  static constexpr double skin_m = 1e-6;

 private:
  template <class Visit>
  void for_each_near(const Vec2& lo, const Vec2& hi, Visit&& visit) const;

  std::vector<Barrier> barriers_;
  Vec3 min_ = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Vec3 max_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  int dims_ = 2;
  double radius_m_ = 0.0;
  // Buckets: barriers whose capsule box overlaps cell c are ids_[start_[c] .. start_[c + 1]).
  Vec2 origin_ = Vec2::Zero();
  double cell_m_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_, ids_;
};

/// First entry time t in [0, 1] of the point p + t d into the capsule of segment a-b with radius r
/// (2D); nullopt when it does not enter (or starts inside and moves away or along). Exposed for tests.
std::optional<double> capsule_entry(const Vec2& p, const Vec2& d, const Vec2& a, const Vec2& b, double r);

}  // namespace rftaxis::world
