#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/channel.hpp"

namespace rftaxis::radio {
namespace {

ChannelSpec office() {
  ChannelSpec spec;
  spec.path_loss = LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = {{Vec2(5, -10), Vec2(5, 10), 6.0}};
  spec.fading.model = FadingSpec::Model::kMultipath;
  spec.nodes = {{"a", Vec3(0, 0, 0), 20.0}, {"b", Vec3(10, 0, 0), 15.0}};
  return spec;
}

TEST(Channel, LargeScaleFieldIsTxMinusPathLossMinusWalls) {
  const auto ch = Channel::realize(office(), 42);
  // 10 m from a across the wall: 20 - (40 + 30) - 6 = -56 dBm.
  EXPECT_NEAR(ch.mean_dbm(0, Vec3(10, 0, 0)), -56.0, 1e-12);
  EXPECT_NEAR(ch.mean_dbm(0, Vec3(-10, 0, 0)), -50.0, 1e-12);
  EXPECT_EQ(ch.received_dbm(0, Vec3(1, 2, 0)), ch.mean_dbm(0, Vec3(1, 2, 0)) + ch.fading_db(0, Vec3(1, 2, 0)));
}

// The grid form (the optimum search's) is mean_dbm point by point, walls and shadowing included,
// up to the shadowing sum's rounding (tests/radio/shadowing_test.cpp bounds it; 1e-9 dB is far
// above it and far below any wall or path-loss slip).
TEST(Channel, LargeScaleFieldOnAGridIsTheFieldPointByPoint) {
  auto spec = office();
  spec.shadowing = ShadowingSpec{4.0, 5.0, 256};
  const auto ch = Channel::realize(spec, 42);
  const std::vector<double> xs = {-4.0, 0.5, 4.9, 5.1, 9.0, 12.5}, ys = {-3.0, 0.25, 7.0};
  std::vector<double> grid(xs.size() * ys.size());
  for (std::size_t node = 0; node < 2; ++node) {
    ch.mean_dbm_on_grid(node, xs, ys, 0.0, grid);
    for (std::size_t j = 0; j < ys.size(); ++j)
      for (std::size_t i = 0; i < xs.size(); ++i)
        EXPECT_NEAR(grid[j * xs.size() + i], ch.mean_dbm(node, Vec3(xs[i], ys[j], 0.0)), 1e-9) << xs[i] << ", " << ys[j];
  }
  std::vector<double> wrong(3);
  EXPECT_THROW(ch.mean_dbm_on_grid(0, xs, ys, 0.0, wrong), std::invalid_argument);
}

TEST(Channel, EachNodeHasItsOwnFadingAndTheSeedFixesIt) {
  const auto ch = Channel::realize(office(), 42);
  const Vec3 x(3.1, 1.7, 0);
  EXPECT_NE(ch.fading_db(0, x), ch.fading_db(1, x));
  EXPECT_EQ(Channel::realize(office(), 42).received_dbm(1, x), ch.received_dbm(1, x));
  EXPECT_NE(Channel::realize(office(), 43).received_dbm(1, x), ch.received_dbm(1, x));
  EXPECT_EQ(*ch.find_node("b"), 1u);
  EXPECT_FALSE(ch.find_node("c").has_value());
}

TEST(Channel, RejectsDuplicateNames) {
  auto spec = office();
  spec.nodes[1].name = spec.nodes[0].name;
  EXPECT_THROW(Channel::realize(spec, 1), Error);
}

}  // namespace
}  // namespace rftaxis::radio
