// The elevation pattern and a node above the receiver's plane (radio/antenna.hpp).
#include "rftaxis/radio/antenna.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/channel.hpp"

namespace rftaxis::radio {
namespace {

TEST(ElevationPattern, GainIsTenQLogCosineOfTheElevation) {
  const ElevationPattern p{2.5};
  EXPECT_EQ(ElevationPattern{}.gain_db(Vec3(0.3, 0.2, -1.0)), 0.0);  // isotropic
  EXPECT_EQ(p.gain_db(Vec3(2.0, -1.0, 0.0)), 0.0);                   // at the horizon
  // 45 degrees below and above: 10 q log10(1/sqrt 2) = -5 q log10 2.
  EXPECT_NEAR(p.gain_db(Vec3(1.0, 0.0, -1.0)), -5.0 * 2.5 * std::log10(2.0), 1e-12);
  EXPECT_NEAR(p.gain_db(Vec3(0.0, 1.0, 1.0)), p.gain_db(Vec3(1.0, 0.0, -1.0)), 1e-12);
  // 60 degrees: cos = 1/2.
  EXPECT_NEAR(p.gain_db(Vec3(1.0, 0.0, std::sqrt(3.0))), 25.0 * std::log10(0.5), 1e-12);
  // The nadir is clamped at 5 cm horizontally, not -inf.
  const double nadir = p.gain_db(Vec3(0.0, 0.0, -1.0));
  EXPECT_NEAR(nadir, 25.0 * std::log10(0.05 / std::hypot(0.05, 1.0)), 1e-12);
  EXPECT_TRUE(std::isfinite(nadir));
  EXPECT_THROW((ElevationPattern{-0.1}.validate()), Error);
  EXPECT_THROW((ElevationPattern{NAN}.validate()), Error);
}

ChannelSpec anchor_above(double height_m, double q, double exponent) {
  ChannelSpec spec;
  spec.path_loss = LogDistancePathLoss{exponent, 1.0, 40.0, LogDistancePathLoss::NearField::kContinued, 0.01};
  Node n{"anchor", Vec3(2.0, 3.0, 0.0), 0.0};
  n.height_m = height_m;
  n.antenna.exponent = q;
  spec.nodes = {n};
  return spec;
}

TEST(ElevationPattern, ANodeAboveThePlaneSeesTheThreeDimensionalDistance) {
  const auto ch = Channel::realize(anchor_above(1.2, 0.0, 2.0), 1);
  for (const double r : {0.0, 0.5, 1.6, 4.0}) {
    const double d = std::hypot(r, 1.2);
    EXPECT_NEAR(ch.mean_dbm(0, Vec3(2.0 + r, 3.0, 0.0)), 0.0 - 40.0 - 20.0 * std::log10(d), 1e-12) << r;
  }
  EXPECT_EQ(ch.node(0).position, Vec3(2.0, 3.0, 0.0));  // the task still sees the node at its position
}

// The received power in the plane h below the antenna peaks on the ring d_h* = h sqrt(q / n)
// (radio/antenna.hpp): found here by a dense scan of mean_dbm, step 1 mm, so within 1 mm.
TEST(ElevationPattern, ThePlanesMaximumLiesOnTheRingOfRadiusHSqrtQOverN) {
  struct Case {
    double h, q, n;
  };
  for (const Case c : {Case{1.0, 2.0, 2.0}, Case{1.3, 3.0, 2.15}, Case{0.55, 6.65, 2.78}, Case{2.0, 0.5, 3.5}}) {
    const auto ch = Channel::realize(anchor_above(c.h, c.q, c.n), 1);
    const double expected = ch.node(0).antenna.peak_horizontal_distance_m(c.h, c.n);
    EXPECT_NEAR(expected, c.h * std::sqrt(c.q / c.n), 1e-15);
    double best_r = 0.0, best = -1e300;
    for (int k = 0; k <= 6000; ++k) {
      const double r = 1e-3 * k;
      for (const double angle : {0.0, 2.1}) {  // any direction: the pattern is symmetric about the vertical
        const double v = ch.mean_dbm(0, Vec3(2.0 + r * std::cos(angle), 3.0 + r * std::sin(angle), 0.0));
        if (v > best) best = v, best_r = r;
      }
    }
    EXPECT_NEAR(best_r, expected, 1.0e-3) << "h " << c.h << " q " << c.q << " n " << c.n;
  }
}

TEST(ElevationPattern, AnIsotropicNodeAtHeightZeroIsTheOldFieldBitForBit) {
  ChannelSpec spec;
  spec.path_loss = LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = {{Vec2(5, -10), Vec2(5, 10), 6.0}};
  spec.nodes = {{"a", Vec3(0, 0, 0), 20.0}};
  const auto ch = Channel::realize(spec, 3);
  const Vec3 x(7.3, -2.1, 0.0);
  EXPECT_EQ(ch.mean_dbm(0, x), 20.0 - ch.path_loss_db(0, x) - ch.wall_loss_db(0, x) + ch.shadowing_db(0, x));
  EXPECT_EQ(ch.antenna_gain_db(0, x), 0.0);
}

TEST(ElevationPattern, AThreeDimensionalWorldRefusesAHeightAndABadPatternIsRefused) {
  auto spec = anchor_above(1.0, 2.0, 2.0);
  spec.dimensions = 3;
  EXPECT_THROW(Channel::realize(spec, 1), Error);
  spec = anchor_above(0.0, -1.0, 2.0);
  EXPECT_THROW(Channel::realize(spec, 1), Error);
}

}  // namespace
}  // namespace rftaxis::radio
