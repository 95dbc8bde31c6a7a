// Swept-disc contact against barriers and bounds (world::FloorPlan): closed-form cases, and a
// property test on random maze-like worlds checked by an independent segment-distance computation.
#include "rftaxis/world/floor_plan.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "rftaxis/core/error.hpp"

namespace rftaxis::world {
namespace {

constexpr double kSkin = FloorPlan::skin_m;

// Distance between segments p0-p1 and q0-q1 (2D), by the four endpoint-to-segment distances unless
// they cross (then 0): the minimum of a convex function pair, computed independently of FloorPlan.
double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double segment_segment(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  const double d1 = cross(p1 - p0, q0 - p0), d2 = cross(p1 - p0, q1 - p0);
  const double d3 = cross(q1 - q0, p0 - q0), d4 = cross(q1 - q0, p1 - q0);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
  return std::min({point_segment(p0, q0, q1), point_segment(p1, q0, q1), point_segment(q0, p0, p1),
                   point_segment(q1, p0, p1)});
}

FloorPlan box_plan(std::vector<Barrier> walls, double r) {
  return FloorPlan(std::move(walls), Vec3(0, 0, 0), Vec3(10, 10, 3), 2, r);
}

TEST(CapsuleEntry, HeadOnAndAtAnEnd) {
  // Moving up toward the segment y = 5, x in [2, 8], radius 0.5, from y = 1: contact at y = 4.5.
  const auto t = capsule_entry(Vec2(5, 1), Vec2(0, 8), Vec2(2, 5), Vec2(8, 5), 0.5);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 3.5 / 8.0, 1e-12);
  // Passing the end (2, 5) at lateral offset 0.3 < r: enters the end disc where
  // (x - 2)^2 + 0.3^2 = 0.25 on the line y = 5.3... here moving along x at y = 5.3 from x = 0.
  const auto e = capsule_entry(Vec2(0, 5.3), Vec2(4, 0), Vec2(2, 5), Vec2(8, 5), 0.5);
  ASSERT_TRUE(e);
  EXPECT_NEAR(*e, (2.0 - std::sqrt(0.25 - 0.09)) / 4.0, 1e-12);
  // Missing it by 0.1 m, and moving away from it.
  EXPECT_FALSE(capsule_entry(Vec2(0, 5.6), Vec2(10, 0), Vec2(2, 5), Vec2(8, 5), 0.5));
  EXPECT_FALSE(capsule_entry(Vec2(5, 1), Vec2(0, -8), Vec2(2, 5), Vec2(8, 5), 0.5));
}

TEST(FloorPlanSweep, StopsShortOfAWallHoweverLongTheMove) {
  const FloorPlan plan = box_plan({{Vec2(5, 0), Vec2(5, 10)}}, 0.2);
  for (double length : {1.0, 10.0, 1e3, 1e6}) {
    const Vec3 from(1, 5, 0), d(length, 0, 0);
    const Contact c = plan.sweep(from, d);
    if (length < 3.8) {
      EXPECT_FALSE(c.blocked);
      continue;
    }
    ASSERT_TRUE(c.blocked) << length;
    const double x = from.x() + c.fraction * length;
    EXPECT_NEAR(x, 5.0 - 0.2 - kSkin, 1e-9 * std::max(1.0, length)) << length;
    EXPECT_LE(x, 5.0 - 0.2);
    EXPECT_NEAR(c.normal.x(), -1.0, 1e-12);
  }
}

TEST(FloorPlanSweep, LeavingAContactIsFreeAndPressingOnIsBlocked) {
  const FloorPlan plan = box_plan({{Vec2(5, 0), Vec2(5, 10)}}, 0.2);
  const Vec3 at(5.0 - 0.2 - kSkin, 5, 0);
  EXPECT_FALSE(plan.sweep(at, Vec3(-1, 0, 0)).blocked);
  EXPECT_FALSE(plan.sweep(at, Vec3(0, 1, 0)).blocked);  // along the wall
  const Contact c = plan.sweep(at, Vec3(0.5, 0.5, 0));
  EXPECT_TRUE(c.blocked);
  EXPECT_LT(c.fraction, 1e-5);
}

TEST(FloorPlanSweep, BoundsStopTheDiscItsRadiusInside) {
  const FloorPlan plan = box_plan({}, 0.3);
  const Contact c = plan.sweep(Vec3(5, 5, 0), Vec3(0, -20, 0));
  ASSERT_TRUE(c.blocked);
  EXPECT_NEAR(5.0 - c.fraction * 20.0, 0.3 + kSkin, 1e-9);
  EXPECT_NEAR(c.normal.y(), 1.0, 1e-12);
  EXPECT_TRUE(plan.free(Vec3(0.3, 5, 0)));
  EXPECT_FALSE(plan.free(Vec3(0.29, 5, 0)));
  EXPECT_THROW(FloorPlan({}, Vec3(0, 0, 0), Vec3(0.5, 10, 0), 2, 0.3), Error);
}

TEST(FloorPlanSweep, AFlyingRobotClearsAPanelOnlyAboveItsTopPlusRadius) {
  const FloorPlan plan({{Vec2(5, 0), Vec2(5, 10), 0.0, 1.0}}, Vec3(0, 0, 0), Vec3(10, 10, 3), 3, 0.2);
  EXPECT_FALSE(plan.sweep(Vec3(1, 5, 1.25), Vec3(8, 0, 0)).blocked);
  EXPECT_TRUE(plan.sweep(Vec3(1, 5, 1.15), Vec3(8, 0, 0)).blocked);
  // Descending onto the top: contact at z = 1.2, normal up.
  const Contact c = plan.sweep(Vec3(5, 5, 2.5), Vec3(0, 0, -2));
  ASSERT_TRUE(c.blocked);
  EXPECT_NEAR(2.5 - 2.0 * c.fraction, 1.2 + kSkin, 1e-9);
  EXPECT_NEAR(c.normal.z(), 1.0, 1e-12);
}

// Random maze-like worlds: grids of wall stubs. Thousands of random moves, each continued from
// where the last one stopped: no swept path ever comes within r of a barrier (exact segment
// distance, tolerance the skin's rounding 1e-9 m), and a blocked move ends within skin + 1e-9 of contact.
TEST(FloorPlanSweep, RandomMovesInMazesNeverComeWithinTheRadiusOfAWall) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Barrier> walls;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        if (u(rng) < 0.35) continue;
        const Vec2 a(i * 2.0, j * 2.0);
        walls.push_back({a, a + (u(rng) < 0.5 ? Vec2(2, 0) : Vec2(0, 2))});
      }
    const double r = 0.15 + 0.2 * u(rng);
    const FloorPlan plan(walls, Vec3(0, 0, 0), Vec3(24, 24, 0), 2, r);
    Vec3 p(1.0, 1.0, 0.0);
    int tries = 0;
    while (!plan.free(p) && tries++ < 1000) p = Vec3(24 * u(rng), 24 * u(rng), 0);
    ASSERT_TRUE(plan.free(p));
    int blocked = 0;
    for (int k = 0; k < 3000; ++k) {
      const double length = k % 10 == 0 ? 30.0 * u(rng) : 2.0 * u(rng);
      const double angle = 2 * 3.141592653589793 * u(rng);
      const Vec3 d(length * std::cos(angle), length * std::sin(angle), 0);
      const Contact c = plan.sweep(p, d);
      const Vec3 q = p + c.fraction * d;
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& w : walls)
        nearest = std::min(nearest, segment_segment(p.head<2>(), q.head<2>(), w.from, w.to));
      for (int a = 0; a < 2; ++a) nearest = std::min({nearest, std::min(p[a], q[a]), 24.0 - std::max(p[a], q[a])});
      ASSERT_GE(nearest, r - 1e-9) << "seed " << seed << " move " << k;
      if (c.blocked) {
        ++blocked;
        // Stopped at contact: the rest of the move would have come within r.
        double rest = std::numeric_limits<double>::infinity();
        const Vec3 end = p + d;
        for (const auto& w : walls) rest = std::min(rest, segment_segment(q.head<2>(), end.head<2>(), w.from, w.to));
        for (int a = 0; a < 2; ++a) rest = std::min({rest, end[a], 24.0 - end[a]});
        EXPECT_LT(rest, r) << "seed " << seed << " move " << k;
        EXPECT_LE(plan.clearance_m(q, 2 * r), r + kSkin + 1e-9);
      } else {
        EXPECT_NEAR(c.fraction, 1.0, 0.0);
      }
      p = q;
    }
    EXPECT_GT(blocked, 100) << "the mazes must actually block";
  }
}

}  // namespace
}  // namespace rftaxis::world
