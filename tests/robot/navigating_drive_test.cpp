// NavigatingDrive (issue 12, "Navigation for goto-style algorithms"): a goto move plans on the
// inflated costmap and drives the plan leg by leg. Checked on a floor 10 m x 10 m with a wall
// x = 5, y in [0, 8] (robot radius r = 0.2 m, costmap 0.1 m cells inflated by r + 0.1 m as the
// scenario runner builds it), against exact geometry:
//  - the costmap blocks a cell whose centre is within the inflation I of a wall, so a straight leg
//    between free cell centres keeps at least I - res/sqrt2 from every wall (world/costmap.hpp): a
//    noise-free robot is never stopped and the true path stays rho_in = I - res/sqrt2 away;
//  - the shortest way from A = (2, 4) to B = (8, 4) keeping rho from the wall wraps the capsule's
//    end disc around C = (5, 8): L(rho) = 2 sqrt(|AC|^2 - rho^2) + rho theta, theta = 2 pi - angle ACB
//    - 2 acos(rho / |AC|) (two tangents and the arc between the tangent points). The driven path is
//    at least L(rho_in); every point farther than rho_out = I + res/sqrt2 from the wall lies in a free
//    cell, and the planner's bends cost at most sqrt2 res each (world/grid_planner.hpp, "Quality"),
//    so it is at most L(rho_out) + n_bends sqrt2 res.
#include "rftaxis/robot/navigating_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../support/clearance_check.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/robot/scripted_drive.hpp"
#include "rftaxis/robot/simulated_robot.hpp"
#include "rftaxis/world/costmap.hpp"

namespace rftaxis::robot {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.2, kResolution = 0.1, kInflation = kRadius + 0.1;
const double kRhoIn = kInflation - kResolution / std::numbers::sqrt2;
const double kRhoOut = kInflation + kResolution / std::numbers::sqrt2;

radio::ChannelSpec one_node() {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.nodes = {{"n", Vec3(9, 9, 0), 20.0}};
  return spec;
}
const radio::Channel& channel() {
  static const radio::Channel ch = radio::Channel::realize(one_node(), 1);
  return ch;
}

PlatformSpec exact_ground() {
  PlatformSpec p;
  p.motor_noise = 0.0;
  return p;
}

// A floor, its planner, and an independent description for testing::worst_clearance_margin.
struct World {
  world::FloorPlan plan;
  world::GridPlanner planner;
  testing::Obstacles obstacles;
  World(const std::vector<world::Barrier>& walls, const Vec3& lo, const Vec3& hi, int dims = 2)
      : plan(walls, lo, hi, dims, kRadius),
        planner(world::make_costmap(plan, kResolution, kInflation)),
        obstacles{walls, {}, lo, hi, dims, kRadius} {}
};

const World& wall_world() {
  static const World w({{Vec2(5, 0), Vec2(5, 8)}}, Vec3(0, 0, 0), Vec3(10, 10, 0));
  return w;
}

// The true path of a SimulatedRobot, knot by knot.
struct Recorder {
  std::vector<Vec3> path;
  explicit Recorder(SimulatedRobot& robot) : path{robot.truth().position} {
    robot.set_move_observer([this](double, const Vec3& p, const Vec3&) { path.push_back(p); });
  }
};

double geodesic_around_end(double rho) {
  const Vec2 a(2, 4), b(8, 4), c(5, 8);
  const double ac = (a - c).norm(), bc = (b - c).norm();
  const double acb = std::acos((a - c).dot(b - c) / (ac * bc));
  const double theta = 2 * kPi - acb - std::acos(rho / ac) - std::acos(rho / bc);
  return std::sqrt(ac * ac - rho * rho) + std::sqrt(bc * bc - rho * rho) + rho * theta;
}

int crossings(const world::FloorPlan& plan, const std::vector<Vec3>& path) {
  int n = 0;
  for (std::size_t i = 1; i < path.size(); ++i) n += plan.crossings(path[i - 1], path[i]);
  return n;
}

TEST(NavigatingDrive, AMoveThroughAWallGoesRoundIt) {
  const World& w = wall_world();
  SimulatedRobot robot(channel(), radio::MeasurementSpec{}, exact_ground(), w.plan, Vec3(2, 4, 0), 1, 2);
  Recorder rec(robot);
  NavigatingDrive nav(robot, w.planner, {Vec3(2, 4, 0)});
  const MoveResult m = nav.move_by(Vec2(6, 0));
  EXPECT_FALSE(m.blocked);
  EXPECT_NEAR((robot.truth().position - Vec3(8, 4, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((m.displacement_m - Vec2(6, 0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(robot.truth().contacts, 0);
  EXPECT_EQ(crossings(w.plan, rec.path), 0);
  EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), kRhoIn - kRadius - 1e-9);
  const double length = robot.truth().path_length_m;
  const auto bends = static_cast<double>(rec.path.size() - 2);
  EXPECT_GE(length, geodesic_around_end(kRhoIn) - 1e-9);
  EXPECT_LE(length, geodesic_around_end(kRhoOut) + bends * std::numbers::sqrt2 * kResolution);
  EXPECT_EQ(nav.stats().plans, 1);
  EXPECT_EQ(nav.stats().projected, 0);
  // The way back is as long (the same wall, mirrored), and a move in the open is one straight leg.
  nav.move_by(Vec2(-6, 0));
  EXPECT_NEAR((robot.truth().position - Vec3(2, 4, 0)).norm(), 0.0, 1e-9);
  EXPECT_GE(robot.truth().path_length_m - length, geodesic_around_end(kRhoIn) - 1e-9);
  const std::size_t knots = rec.path.size();
  nav.move_by(Vec2(-1, 1));
  EXPECT_EQ(rec.path.size(), knots + 1);
  EXPECT_NEAR((rec.path.back() - Vec3(1, 5, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((rec.path.back() - rec.path[rec.path.size() - 2]).norm(), std::sqrt(2.0), 1e-9);
}

// The goal rule: a goal inside the wall (or within its inflation) goes to the free cell reachable
// from the robot whose centre is nearest the goal; the move says blocked. That centre is more than I
// from the wall (a free cell) and, as every point rho_out from the wall has a free cell whose centre
// lies within res/sqrt2 of it, at most I + sqrt2 res from a goal on the wall.
TEST(NavigatingDrive, AGoalInsideAWallGoesToTheNearestReachableFreeCell) {
  const World& w = wall_world();
  for (const Vec2& goal : {Vec2(5, 4), Vec2(4.85, 2.5), Vec2(5.1, 6.0)}) {
    SimulatedRobot robot(channel(), radio::MeasurementSpec{}, exact_ground(), w.plan, Vec3(2, 4, 0), 1, 2);
    Recorder rec(robot);
    NavigatingDrive nav(robot, w.planner, {Vec3(2, 4, 0)});
    const MoveResult m = nav.move_by(goal - Vec2(2, 4));
    EXPECT_TRUE(m.blocked) << goal.transpose();
    EXPECT_EQ(nav.stats().projected, 1);
    const Vec2 end = robot.truth().position.head<2>();
    // Brute force: the free cell centre nearest the goal (every free cell of this floor is reachable).
    const auto& geo = w.planner.geometry();
    double nearest = std::numeric_limits<double>::infinity();
    for (int y = 0; y < geo.height; ++y)
      for (int x = 0; x < geo.width; ++x)
        if (!w.planner.costmap().is_blocked({x, y})) nearest = std::min(nearest, (geo.centre_of({x, y}) - goal).norm());
    EXPECT_NEAR((end - goal).norm(), nearest, 1e-9) << goal.transpose();
    const double to_wall = testing::point_segment_distance(goal, Vec2(5, 0), Vec2(5, 8));
    EXPECT_GT((end - goal).norm(), kInflation - to_wall - 1e-9);
    EXPECT_LE((end - goal).norm(), kInflation + std::numbers::sqrt2 * kResolution);
    EXPECT_EQ(crossings(w.plan, rec.path), 0);
    EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), kRhoIn - kRadius - 1e-9);
    EXPECT_NEAR((m.displacement_m - (end - Vec2(2, 4))).norm(), 0.0, 1e-9);
  }
}

// A goal cut off from the robot (inside a sealed room, or outside the room the robot is sealed in)
// is projected to the nearest free cell of the robot's own side: it never enters the other side.
// Reachability is judged independently: a cell is on the robot's side when its centre is on the
// same side of the room's square.
TEST(NavigatingDrive, AGoalCutOffFromTheRobotGoesToTheNearestCellOnItsSide) {
  const std::vector<world::Barrier> room = {{Vec2(6, 6), Vec2(9, 6)}, {Vec2(9, 6), Vec2(9, 9)},
                                            {Vec2(9, 9), Vec2(6, 9)}, {Vec2(6, 9), Vec2(6, 6)}};
  const World w(room, Vec3(0, 0, 0), Vec3(10, 10, 0));
  auto inside = [](const Vec2& p) { return p.x() > 6 && p.x() < 9 && p.y() > 6 && p.y() < 9; };
  struct Case {
    Vec2 start, goal;
  };
  for (const Case& c : {Case{Vec2(2, 2), Vec2(7.5, 7.5)}, Case{Vec2(7, 7), Vec2(2, 3)}}) {
    SimulatedRobot robot(channel(), radio::MeasurementSpec{}, exact_ground(), w.plan, to_vec3(c.start), 1, 2);
    Recorder rec(robot);
    NavigatingDrive nav(robot, w.planner, {to_vec3(c.start)});
    const MoveResult m = nav.move_by(c.goal - c.start);
    EXPECT_TRUE(m.blocked);
    const auto& geo = w.planner.geometry();
    double nearest = std::numeric_limits<double>::infinity();
    for (int y = 0; y < geo.height; ++y)
      for (int x = 0; x < geo.width; ++x) {
        const Vec2 centre = geo.centre_of({x, y});
        if (!w.planner.costmap().is_blocked({x, y}) && inside(centre) == inside(c.start))
          nearest = std::min(nearest, (centre - c.goal).norm());
      }
    const Vec2 end = robot.truth().position.head<2>();
    EXPECT_EQ(inside(end), inside(c.start));
    EXPECT_NEAR((end - c.goal).norm(), nearest, 1e-9);
    EXPECT_EQ(crossings(w.plan, rec.path), 0);
    EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), kRhoIn - kRadius - 1e-9);
    EXPECT_EQ(robot.truth().contacts, 0);
  }
}

// Nothing reachable at all (a corridor narrower than twice the inflation: the robot fits, the
// costmap has no free cell): the move does nothing and says blocked.
TEST(NavigatingDrive, NoReachableCellDoesNothing) {
  const world::FloorPlan plan({}, Vec3(0, 0, 0), Vec3(10, 0.55, 0), 2, kRadius);
  const world::GridPlanner planner(world::make_costmap(plan, kResolution, kInflation));
  ScriptedDrive base(ScriptedDriveOptions{});
  NavigatingDrive nav(base, planner, {Vec3(1, 0.275, 0)});
  const MoveResult m = nav.move_by(Vec2(3, 0));
  EXPECT_TRUE(m.blocked);
  EXPECT_EQ(m.displacement_m, Vec2(0, 0));
  EXPECT_EQ(base.moves(), 0);
  EXPECT_EQ(base.now_s(), 0.0);
  EXPECT_EQ(nav.stats().unreachable, 1);
  EXPECT_EQ(nav.stats().plans, 0);
  // A zero move is no move at all; a move of the wrong dimension is refused.
  EXPECT_FALSE(nav.move_by(Vec2(0, 0)).blocked);
  EXPECT_EQ(nav.stats().moves, 1);
  EXPECT_THROW(nav.move_by(Vec3(1, 0, 0)), Error);
}

// 3D: the plan is in x-y and z follows the path's length linearly, from the start's height to the
// goal's: after each leg, z - z0 = (z1 - z0) s / S (s the x-y length driven, S the plan's).
TEST(NavigatingDrive, HeightFollowsThePathLinearlyIn3D) {
  const World w({{Vec2(5, 0), Vec2(5, 8), 0.0, 3.0}}, Vec3(0, 0, 0), Vec3(10, 10, 3), 3);
  ScriptedDriveOptions so;
  so.dimensions = 3;
  ScriptedDrive base(so);
  std::vector<Vec3> ends{Vec3(2, 4, 1)};
  base.set_command_observer([&](const DriveCommand& c) { ends.push_back(Vec3(2, 4, 1) + to_vec3(c.odometry_end)); });
  NavigatingDrive nav(base, w.planner, {Vec3(2, 4, 1)});
  for (const Vec3& goal : {Vec3(8, 4, 2.5), Vec3(2, 4, 0.5), Vec3(3, 5, 1.5)}) {
    const Vec3 from = ends.back();
    const std::size_t first = ends.size();
    const MoveResult m = nav.move_by(goal - from);
    EXPECT_FALSE(m.blocked);
    ASSERT_GT(ends.size(), first);
    EXPECT_NEAR((ends.back() - goal).norm(), 0.0, 1e-9);
    double total = 0;
    for (std::size_t i = first; i < ends.size(); ++i) total += (ends[i] - ends[i - 1]).head<2>().norm();
    EXPECT_GE(total, (goal - from).head<2>().norm() - 1e-9);
    double s = 0;
    for (std::size_t i = first; i < ends.size(); ++i) {
      s += (ends[i] - ends[i - 1]).head<2>().norm();
      EXPECT_NEAR(ends[i].z(), from.z() + (goal.z() - from.z()) * s / total, 1e-9) << "leg " << i - first;
    }
    EXPECT_EQ(crossings(w.plan, ends), 0);
  }
  EXPECT_GT(ends.size(), 4u);  // the first move went round the wall: several legs
  // A purely vertical move is one leg straight up.
  const std::size_t before = ends.size();
  nav.move_by(Vec3(0, 0, 1));
  EXPECT_EQ(ends.size(), before + 1);
  EXPECT_NEAR((ends.back() - Vec3(3, 5, 2.5)).norm(), 0.0, 1e-9);
}

// 3D: a goal above the ceiling (or below the floor) is projected to the highest (lowest) height the
// navigation allows, like a goal outside the free cells: the robot never flies into the ceiling.
TEST(NavigatingDrive, AGoalBeyondTheCeilingIsProjectedToTheAllowedHeight) {
  const World w({{Vec2(5, 0), Vec2(5, 8), 0.0, 3.0}}, Vec3(0, 0, 0), Vec3(10, 10, 3), 3);
  radio::ChannelSpec spec = one_node();
  spec.dimensions = 3;
  const auto ch = radio::Channel::realize(spec, 1);
  PlatformSpec flying = exact_ground();
  flying.flying = true;
  flying.dimensions = 3;
  SimulatedRobot robot(ch, radio::MeasurementSpec{}, flying, w.plan, Vec3(2, 4, 1), 1, 2);
  Recorder rec(robot);
  NavigationOptions o{Vec3(2, 4, 1)};
  o.z_min_m = kInflation, o.z_max_m = 3.0 - kInflation;
  NavigatingDrive nav(robot, w.planner, o);
  const MoveResult up = nav.move_by(Vec3(6, 0, 4));  // to z = 5, above the 3 m ceiling
  EXPECT_TRUE(up.blocked);
  EXPECT_NEAR((robot.truth().position - Vec3(8, 4, 3.0 - kInflation)).norm(), 0.0, 1e-9);
  const MoveResult down = nav.move_by(Vec3(0, 0, -10));
  EXPECT_TRUE(down.blocked);
  EXPECT_NEAR((robot.truth().position - Vec3(8, 4, kInflation)).norm(), 0.0, 1e-9);
  EXPECT_EQ(nav.stats().projected, 2);
  EXPECT_EQ(robot.truth().contacts, 0);
  EXPECT_EQ(crossings(w.plan, rec.path), 0);
  EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), kRhoIn - kRadius - 1e-9);
  // Within the allowed heights a goal is not projected.
  EXPECT_FALSE(nav.move_by(Vec3(0, 0, 1)).blocked);
  EXPECT_EQ(nav.stats().projected, 2);
  ScriptedDrive base(ScriptedDriveOptions{});
  EXPECT_THROW(NavigatingDrive(base, w.planner, {Vec3(1, 1, 1), 1, 2.0, 1.0}), Error);
}

// A base whose wheels drift: every move is turned by `angle_rad` in the world (a heading bias)
// while its odometry reports the commanded move (times the fraction achieved), as wheel encoders
// would. Contacts come back in the odometry frame.
class DriftingBase final : public Drive {
 public:
  DriftingBase(SimulatedRobot& robot, double angle_rad) : robot_(robot), angle_(angle_rad) {}
  MoveResult move_by(const VecN& d) override {
    MoveResult m = robot_.move_by(rotate(d, angle_));
    const double fraction = d.norm() > 0 ? m.displacement_m.norm() / d.norm() : 0.0;
    m.displacement_m = fraction * d;
    if (m.blocked) m.contact_normal = rotate(m.contact_normal, -angle_);
    odometry_ += m.displacement_m;
    ++moves_;
    return m;
  }
  void hold(double t) override { robot_.hold(t); }
  double now_s() const override { return robot_.now_s(); }
  VecN odometry_at(double) const override { return odometry_; }
  VecN odometry() const override { return odometry_; }
  int dimensions() const override { return 2; }
  int moves() const { return moves_; }

 private:
  static VecN rotate(const VecN& v, double a) {
    return Vec2(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
  }
  SimulatedRobot& robot_;
  double angle_;
  VecN odometry_ = Vec2::Zero();
  int moves_ = 0;
};

// Drifting clockwise, the first leg toward the wall's end (heading ~56 deg) runs into the wall's side
// (heading ~47 deg reaches x = 5 - r at y ~ 7 < 8): a contact, after which the drive re-plans from
// where it slid to along the wall, at most max_replans times; the move says blocked exactly when it
// did not get (by its odometry) to the goal; the wall is never crossed.
TEST(NavigatingDrive, ContactsReplanFromWhereTheRobotStands) {
  const World& w = wall_world();
  for (const int max_replans : {0, 1, 4}) {
    for (const double angle : {-0.15, -0.25}) {
      SimulatedRobot robot(channel(), radio::MeasurementSpec{}, exact_ground(), w.plan, Vec3(2, 4, 0), 1, 2);
      Recorder rec(robot);
      DriftingBase base(robot, angle);
      NavigatingDrive nav(base, w.planner, {Vec3(2, 4, 0), max_replans});
      const MoveResult m = nav.move_by(Vec2(6, 0));
      EXPECT_GE(robot.truth().contacts, 1) << "angle " << angle;
      EXPECT_GE(nav.stats().replans, std::min(1, max_replans));
      EXPECT_LE(nav.stats().replans, max_replans);
      EXPECT_EQ(nav.stats().plans, 1 + nav.stats().replans);
      const bool arrived = (base.odometry() - Vec2(6, 0)).norm() < 1e-9;
      EXPECT_EQ(m.blocked, !arrived);
      EXPECT_NEAR((m.displacement_m - base.odometry()).norm(), 0.0, 1e-12);  // what its odometry says
      EXPECT_EQ(crossings(w.plan, rec.path), 0);
      EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), -1e-6);
    }
  }
}

// Re-planning pays under random drift: with motor noise 0.08 m/sqrt(m) (drift ~0.25 m over the
// 10 m way round, beyond the costmap's 0.1 m margin) many moves meet the wall; with re-plans the
// robot gets (by its odometry) to the goal more often than without, by more than 3 standard errors
// of the difference of the two rates (binomial, one-sided ~0.1 % false alarm if they were equal).
// (Before legs slid on after a contact, both rates were 0.68 on these seeds: every re-plan from the
// contact met the same wall again.)
TEST(NavigatingDrive, ReplanningAfterContactsReachesTheGoalMoreOften) {
  const World& w = wall_world();
  PlatformSpec noisy = exact_ground();
  noisy.motor_noise = 0.08;
  const int n = 200;
  auto rate = [&](int max_replans, int* contacts) {
    int arrived = 0;
    for (int seed = 1; seed <= n; ++seed) {
      SimulatedRobot robot(channel(), radio::MeasurementSpec{}, noisy, w.plan, Vec3(2, 4, 0),
                           derive_seed(77, static_cast<std::uint64_t>(seed)), 2);
      Recorder rec(robot);
      NavigatingDrive nav(robot, w.planner, {Vec3(2, 4, 0), max_replans});
      const MoveResult m = nav.move_by(Vec2(6, 0));
      arrived += m.blocked ? 0 : 1;
      *contacts += robot.truth().contacts > 0 ? 1 : 0;
      EXPECT_LE(nav.stats().replans, max_replans);
      EXPECT_EQ(crossings(w.plan, rec.path), 0);
      EXPECT_GE(testing::worst_clearance_margin(w.obstacles, rec.path), -1e-6);
    }
    return static_cast<double>(arrived) / n;
  };
  int contacts0 = 0, contacts4 = 0;
  const double p0 = rate(0, &contacts0), p4 = rate(4, &contacts4);
  const double se = std::sqrt(p0 * (1 - p0) / n + p4 * (1 - p4) / n);
  EXPECT_GT(contacts0, n / 10) << "too few contacts: the test would check nothing";
  EXPECT_GT(p4 - p0, 3 * se) << "without re-plans " << p0 << ", with " << p4 << " (" << contacts0 << " contacts)";
}

TEST(NavigatingDrive, RejectsBadOptions) {
  ScriptedDrive base(ScriptedDriveOptions{});
  EXPECT_THROW(NavigatingDrive(base, wall_world().planner, {Vec3(1, 1, 0), -1}), Error);
  EXPECT_THROW(NavigatingDrive(base, wall_world().planner, {Vec3(NAN, 1, 0), 1}), Error);
}

}  // namespace
}  // namespace rftaxis::robot
