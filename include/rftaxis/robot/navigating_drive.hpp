#pragma once
// A Drive that navigates, as a base with ROS move_base and a map does: move_by(d) plans a path on
// the floor plan's costmap (world::GridPlanner: A* on the inflated grid, 8-connected, smoothed) from
// where the robot believes it is to where d would take it, and drives it leg by leg through the
// base Drive, re-planning from where it stands when a leg is stopped by contact.
//
// Where it believes it is: map position = map_from_odometry + odometry, the start pose given to it
// (as to amcl) plus dead reckoning. The costmap's inflation margin absorbs the drift; a leg stopped
// by contact slides on by the rest of the leg along the obstacle's tangent (a bumper-guided base),
// then the drive re-plans from there. (Re-planning at the contact itself does not help: the belief
// is as far off as before, and the new plan's first leg meets the same wall.) The goal rule: a goal the robot cannot reach (inside an obstacle or its inflation, or
// cut off) is projected to the nearest free cell reachable from where it is
// (GridPlanner::nearest_reachable); the move then reports blocked, with what it achieved.
// In 3D the plan is in x-y (every barrier treated as full height) and z follows linearly along
// the path's length; a goal height outside [z_min_m, z_max_m] (the heights the costmap allows: the
// floor and ceiling inflated as the side walls are) is projected into it, as a goal outside the
// costmap's free cells is, and the move reports blocked.
#include <limits>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/world/grid_planner.hpp"

namespace rftaxis::robot {

struct NavigationOptions {
  /// Map position of odometry zero: the robot's start pose on the map.
  Vec3 map_from_odometry = Vec3::Zero();
  int max_replans = 4;  ///< per move: contacts after which it gives up on the goal (>= 0)
  /// 3D: the heights the robot's centre may be sent to (z_min_m <= z_max_m); ignored in 2D.
  double z_min_m = -std::numeric_limits<double>::infinity();
  double z_max_m = std::numeric_limits<double>::infinity();
};

/// Counters since construction.
struct NavigationStats {
  long moves = 0;        ///< move_by calls that moved
  long plans = 0;        ///< paths planned (first plans and re-plans)
  long replans = 0;      ///< after a contact
  long projected = 0;    ///< goals moved to the nearest reachable free cell
  long unreachable = 0;  ///< moves with no reachable goal at all (nothing done)
};

class NavigatingDrive final : public Drive {
 public:
  /// The base and the planner must outlive it.
  NavigatingDrive(Drive& base, const world::GridPlanner& planner, NavigationOptions options);

  MoveResult move_by(const VecN& displacement_m) override;
  void hold(double duration_s) override { base_.hold(duration_s); }
  double now_s() const override { return base_.now_s(); }
  VecN odometry_at(double time_s) const override { return base_.odometry_at(time_s); }
  VecN odometry() const override { return base_.odometry(); }
  int dimensions() const override { return base_.dimensions(); }

  const NavigationStats& stats() const { return stats_; }

 private:
  Vec3 map_position() const { return options_.map_from_odometry + to_vec3(base_.odometry()); }

  Drive& base_;
  const world::GridPlanner& planner_;
  NavigationOptions options_;
  NavigationStats stats_;
};

}  // namespace rftaxis::robot
