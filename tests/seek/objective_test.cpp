#include <gtest/gtest.h>

#include <cmath>

#include "rftaxis/core/units.hpp"
#include "rftaxis/seek/objective.hpp"

namespace rftaxis::seek {
namespace {

TEST(Objective, BridgeIsMinusTwiceTheWeakerLinkAboveTheFloor) {
  const Objective bridge = BridgeObjective{0, 1, -90.0};
  EXPECT_DOUBLE_EQ(combine(bridge, -60.0, -70.0), -40.0);  // f = 30, 20: |10| - |50|
  EXPECT_DOUBLE_EQ(combine(bridge, -95.0, -70.0), 0.0);  // below the floor f1 = 0: |0 - 20| - |20| = 0
  EXPECT_EQ(sense(bridge), optim::Sense::kMinimize);
  EXPECT_EQ(sense(Objective{SeekObjective{0}}), optim::Sense::kMaximize);
}

// Two equal nodes in free space: the bridge optimum is the midpoint (equal signal, max sum).
TEST(Objective, BridgeOptimumOfTwoEqualNodesIsTheMidpoint) {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.nodes = {{"a", Vec3(4, 10, 0), 20.0}, {"b", Vec3(30, 6, 0), 20.0}};
  const auto ch = radio::Channel::realize(spec, 1);
  const Vec3 opt = large_scale_optimum(BridgeObjective{0, 1, -95.0}, ch, Vec3(0, 0, 0), Vec3(40, 20, 0), 2);
  EXPECT_NEAR((opt - Vec3(17, 8, 0)).norm(), 0.0, 0.01);
}

TEST(Objective, BridgeObservationsPairNearestPackets) {
  const Objective bridge = BridgeObjective{0, 1, -90.0};
  const std::vector<robot::RssiReading> r = {{0.00, 0, -60}, {0.01, 1, -70}, {0.50, 1, -50}, {0.52, 0, -80}};
  std::vector<optim::Observation> out;
  append_observations(bridge, r, 0, 0.05, [](double t) { return Eigen::VectorXd::Constant(1, t); }, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].value, combine(bridge, -60, -70));
  EXPECT_DOUBLE_EQ(out[1].value, combine(bridge, -80, -50));
  EXPECT_NEAR(out[1].offset[0], 0.51, 1e-12);
}

// Where a perfect local taxis ends. Without shadowing a node's field rises monotonically toward it
// (a wall is a step the ascent crosses): the ascent ends at the edge of the flat top d <= d0.
TEST(LargeScaleAscent, WithoutShadowingReachesTheNodeThroughAWall) {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = {{Vec2(10, 0), Vec2(10, 20), 8.0}};
  spec.nodes = {{"a", Vec3(16, 12, 0), 20.0}};
  const auto ch = radio::Channel::realize(spec, 1);
  const double step = 0.05;
  const world::FloorPlan open({}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, 0.0);  // a radio-only wall
  const auto ascent = large_scale_ascent(SeekObjective{0}, ch, Vec3(3, 4, 0), open, Vec3(16, 12, 0), 0.0, step);
  EXPECT_LE((ascent.end - Vec3(16, 12, 0)).norm(), 1.0 + 2 * step);  // d0 plus the last step's overshoot
  // A radial field: the ascent runs straight at the node, |start - node| - d0, to within a step.
  EXPECT_NEAR(ascent.path_m, (Vec3(16, 12, 0) - Vec3(3, 4, 0)).norm() - 1.0, 2 * step);
  const auto reach = large_scale_ascent(SeekObjective{0}, ch, Vec3(3, 4, 0), open, Vec3(16, 12, 0), 2.0, step);
  EXPECT_TRUE(reach.reached);
  EXPECT_NEAR(reach.path_m, (Vec3(16, 12, 0) - Vec3(3, 4, 0)).norm() - 2.0, 2 * step);
}

// A wall that blocks: the ascent presses against it and slides along its tangent toward the node's
// height. With a door at its end (y > 14, the node at y = 17) the slide carries it round to the node;
// without one it ends against the wall,
// its centre exactly the robot's radius from it (to the contact skin), not through it.
TEST(LargeScaleAscent, SlidesAlongABlockingWallThroughItsDoorOrStopsAtIt) {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = {{Vec2(10, 0), Vec2(10, 14), 8.0}};
  spec.nodes = {{"a", Vec3(16, 17, 0), 20.0}};
  const auto ch = radio::Channel::realize(spec, 1);
  const double r = 0.2;
  const world::FloorPlan door({{Vec2(10, 0), Vec2(10, 14)}}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, r);
  const auto through = large_scale_ascent(SeekObjective{0}, ch, Vec3(3, 10, 0), door, Vec3(16, 17, 0), 1.0);
  EXPECT_TRUE(through.reached);
  // Its path is at least the geodesic round the wall's end (10, 14) dilated by r, less the radius 1 m.
  const Vec2 corner(10, 14 + r);
  EXPECT_GE(through.path_m, (corner - Vec2(3, 10)).norm() + (Vec2(16, 17) - corner).norm() - 1.0 - 1e-9);
  const world::FloorPlan closed({{Vec2(10, 0), Vec2(10, 20)}}, Vec3(0, 0, 0), Vec3(20, 20, 0), 2, r);
  const auto stuck = large_scale_ascent(SeekObjective{0}, ch, Vec3(3, 10, 0), closed, Vec3(16, 17, 0), 1.0);
  EXPECT_FALSE(stuck.reached);
  EXPECT_LE(stuck.end.x(), 10.0 - r);
  EXPECT_NEAR(stuck.end.x(), 10.0 - r, 1e-3);
}

// With strong shadowing some starts are trapped; every end point is then a local peak: nothing
// within 0.5 m is higher by more than the curvature over one step could explain (0.05 dB).
TEST(LargeScaleAscent, EndsAtTheNodeOrAtALocalPeak) {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.shadowing = radio::ShadowingSpec{6.0, 5.0, 256, 5.0};
  spec.nodes = {{"a", Vec3(20, 10, 0), 20.0}};
  const auto ch = radio::Channel::realize(spec, 3);
  const Vec3 node(20, 10, 0), lo(0, 0, 0), hi(40, 20, 0);
  int trapped = 0;
  for (int i = 0; i < 20; ++i) {
    const Vec3 start(1.0 + 2.0 * i, i % 2 ? 3.0 : 17.0, 0.0);
    const auto ascent = large_scale_ascent(SeekObjective{0}, ch, start, world::FloorPlan({}, lo, hi, 2, 0.0), node, 1.0);
    const Vec3 end = ascent.end;
    EXPECT_EQ(ascent.reached, (end - node).norm() <= 1.0);
    if (ascent.reached) continue;
    ++trapped;
    const double top = ch.mean_dbm(0, end);
    for (double r : {0.25, 0.5})
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * kPi * k / 16;
        const Vec3 x = end + r * Vec3(std::cos(a), std::sin(a), 0);
        if (x.x() < lo.x() || x.x() > hi.x() || x.y() < lo.y() || x.y() > hi.y()) continue;
        EXPECT_LE(ch.mean_dbm(0, x), top + 0.05) << "start " << start.transpose() << " end " << end.transpose();
      }
  }
  EXPECT_GT(trapped, 0);  // sigma = 6 dB over 20 starts: the test would be vacuous otherwise
  EXPECT_LT(trapped, 20);
}

}  // namespace
}  // namespace rftaxis::seek
