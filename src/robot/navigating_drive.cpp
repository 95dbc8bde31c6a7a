#include "rftaxis/robot/navigating_drive.hpp"

#include <algorithm>
#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::robot {

NavigatingDrive::NavigatingDrive(Drive& base, const world::GridPlanner& planner, NavigationOptions options)
    : base_(base), planner_(planner), options_(options) {
  if (options_.max_replans < 0) throw Error("NavigationOptions::max_replans: must be >= 0");
  if (!options_.map_from_odometry.allFinite()) throw Error("NavigationOptions::map_from_odometry: not finite");
  if (!(options_.z_min_m <= options_.z_max_m)) throw Error("NavigationOptions: z_min_m must be <= z_max_m");
}

MoveResult NavigatingDrive::move_by(const VecN& displacement_m) {
  const int p = base_.dimensions();
  if (displacement_m.size() != p || !displacement_m.allFinite())
    throw Error("NavigatingDrive::move_by: displacement is not finite or not of the drive's dimension");
  const VecN start = base_.odometry();
  MoveResult out{VecN::Zero(p), false, VecN::Zero(p)};
  if (displacement_m.norm() == 0.0) return out;
  ++stats_.moves;
  const Vec3 from = map_position();
  const Vec3 wanted = from + to_vec3(displacement_m);
  const auto goal = planner_.nearest_reachable(wanted.head<2>(), from.head<2>());
  if (!goal) {
    ++stats_.unreachable;
    out.blocked = true;
    return out;
  }
  const double z_goal = p == 3 ? std::clamp(wanted.z(), options_.z_min_m, options_.z_max_m) : wanted.z();
  const bool projected = (*goal - wanted.head<2>()).norm() > 1e-9 || z_goal != wanted.z();
  if (projected) ++stats_.projected;
  bool arrived = false;
  for (int attempt = 0; attempt <= options_.max_replans && !arrived; ++attempt) {
    const Vec3 here = map_position();
    const auto path = planner_.plan(here.head<2>(), *goal);
    ++stats_.plans;
    if (attempt > 0) ++stats_.replans;
    if (!path) break;
    const double total = world::path_length_m(*path);
    double along = 0.0;
    bool stopped = false;
    for (std::size_t i = 1; i < path->size() && !stopped; ++i) {
      along += ((*path)[i] - (*path)[i - 1]).norm();
      Vec3 target = Vec3::Zero();
      target.head<2>() = (*path)[i];
      // z follows the path's length linearly from where this plan started to the goal's height.
      target.z() = total > 0.0 ? here.z() + (z_goal - here.z()) * along / total : z_goal;
      const VecN leg = from_vec3(target - map_position(), p);
      if (leg.norm() == 0.0) continue;
      const MoveResult m = base_.move_by(leg);
      if (m.blocked) {
        stopped = true;
        out.contact_normal = m.contact_normal;
        // Slide on by the rest of the leg along what it touched (bumper-guided), then re-plan from
        // there: re-planning from the contact itself, with the same drift, meets the same wall again.
        VecN rest = leg - m.displacement_m;
        rest -= rest.dot(m.contact_normal) * m.contact_normal;
        if (rest.norm() > 1e-6) base_.move_by(rest);
      }
    }
    if (!stopped) {
      // A 2D path can end at the goal in x-y while z still differs (a vertical move).
      const VecN rest = from_vec3(Vec3((*goal).x(), (*goal).y(), z_goal) - map_position(), p);
      const MoveResult m = rest.norm() > 1e-12 ? base_.move_by(rest) : MoveResult{};
      if (m.blocked) {
        out.contact_normal = m.contact_normal;
      } else {
        arrived = true;
      }
    }
  }
  out.displacement_m = base_.odometry() - start;
  out.blocked = projected || !arrived;
  return out;
}

}  // namespace rftaxis::robot
