#include "rftaxis/optim/chemotaxis.hpp"

#include "rftaxis/core/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "rftaxis/experiment/statistics.hpp"

namespace rftaxis::optim {
namespace {

// Distance to the peak of the noiseless cone y = -|x - x*| after each block of moves, per seed.
std::vector<std::vector<double>> distances(const ChemotaxisOptions& o, bool always_tumble,
                                           int seeds, int blocks, int block) {
  std::vector<std::vector<double>> d(blocks + 1, std::vector<double>(seeds));
  const Eigen::Vector2d peak(20.0, 0.0);
  for (int s = 0; s < seeds; ++s) {
    Rng rng(derive_seed(99, static_cast<std::uint64_t>(s)));
    Chemotaxis chemo(o);
    Eigen::VectorXd x = Eigen::Vector2d::Zero();
    d[0][s] = (x - peak).norm();
    for (int b = 1; b <= blocks; ++b) {
      for (int m = 0; m < block; ++m) {
        // The control "always tumble" feeds a value that always looks worse: a random walk.
        const double y = always_tumble ? -1e9 * (b * block + m) : -(x - peak).norm();
        x += chemo.next_move(y, rng);
      }
      d[b][s] = (x - peak).norm();
    }
  }
  return d;
}

// Climbing in expectation: the mean of the paired decrease over each block of 10 moves is
// positive by more than 3 of its standard errors, as long as the walker is farther than
// 5 run lengths from the peak (closer, the drift fades to the run-length jitter). Control: a
// random walk with the same steps ends at E|x| ~ sqrt(20^2 + n l^2) ~ 21 from the peak;
// chemotaxis must end below a quarter of the start distance, by more than 3 s.e.
TEST(Chemotaxis, ClimbsNoiselessConeFromAfar) {
  ChemotaxisOptions o;
  o.run_length = 0.5;
  const int seeds = 200, blocks = 20, block = 10;
  const auto d = distances(o, false, seeds, blocks, block);
  for (int b = 1; b <= blocks; ++b) {
    const double before = experiment::sample_moments(d[b - 1]).mean;
    if (before < 5.0 * o.run_length) break;
    std::vector<double> gain(seeds);
    for (int s = 0; s < seeds; ++s) gain[s] = d[b - 1][s] - d[b][s];
    const auto g = experiment::sample_moments(gain);
    EXPECT_GT(g.mean, 3.0 * g.se_mean) << "block " << b << ", mean distance " << before;
  }
  const auto end = experiment::sample_moments(d[blocks]);
  EXPECT_LT(end.mean + 3.0 * end.se_mean, 0.25 * 20.0);
  const auto walk = experiment::sample_moments(distances(o, true, seeds, blocks, block)[blocks]);
  EXPECT_GT(walk.mean - 3.0 * walk.se_mean, 0.25 * 20.0);
}

TEST(Chemotaxis, KeepsHeadingWhileImprovingAndTumblesOnWorsening) {
  ChemotaxisOptions o;
  o.dimension = 3;
  o.run_length = 2.0;
  Chemotaxis c(o);
  Rng rng(1);
  const Eigen::VectorXd first = c.next_move(0.0, rng);
  EXPECT_NEAR(first.norm(), 2.0, 1e-12);
  EXPECT_EQ(c.next_move(1.0, rng), first);  // better: keep going
  EXPECT_EQ(c.next_move(1.0, rng), first);  // equal: keep going
  EXPECT_EQ(c.tumbles(), 0);
  const Eigen::VectorXd after = c.next_move(0.5, rng);  // worse: tumble
  EXPECT_EQ(c.tumbles(), 1);
  EXPECT_NE(after, first);
  EXPECT_NEAR(after.norm(), 2.0, 1e-12);
  c.next_move(std::numeric_limits<double>::quiet_NaN(), rng);  // not finite: tumble
  EXPECT_EQ(c.tumbles(), 2);
  EXPECT_EQ(c.moves(), 5);
}

TEST(Chemotaxis, HysteresisIgnoresSmallWorsening) {
  ChemotaxisOptions o;
  o.hysteresis = 1.0;
  o.sense = Sense::kMinimize;
  Chemotaxis c(o);
  Rng rng(2);
  const Eigen::VectorXd first = c.next_move(0.0, rng);
  EXPECT_EQ(c.next_move(0.9, rng), first);  // worse (minimising) by 0.9 < 1: keep
  c.next_move(2.0, rng);                    // worse by 1.1: tumble
  EXPECT_EQ(c.tumbles(), 1);
}

TEST(Chemotaxis, ValidatesOptions) {
  ChemotaxisOptions o;
  o.run_length = 0.0;
  EXPECT_THROW(Chemotaxis{o}, Error);
  o = ChemotaxisOptions{};
  o.hysteresis = -1.0;
  EXPECT_THROW(Chemotaxis{o}, Error);
}

}  // namespace
}  // namespace rftaxis::optim
