#include "rftaxis/optim/gains.hpp"

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace rftaxis::optim {
namespace {

TEST(GainSchedule, PowerLaws) {
  const GainSchedule g{2.0, 9.0, 0.602, 0.5, 0.101};
  EXPECT_DOUBLE_EQ(g.a_k(0), 2.0 / std::pow(10.0, 0.602));
  EXPECT_DOUBLE_EQ(g.a_k(90), 2.0 / std::pow(100.0, 0.602));
  EXPECT_DOUBLE_EQ(g.h_k(0), 0.5);
  EXPECT_DOUBLE_EQ(g.h_k(99), 0.5 / std::pow(100.0, 0.101));
}

TEST(GainSchedule, ValidateNamesSymbolAndValue) {
  GainSchedule g;
  EXPECT_NO_THROW(g.validate());
  g.a = -1.0;
  try {
    g.validate();
    FAIL() << "expected rftaxis::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("optim.gains.a"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  g = GainSchedule{};
  g.h = 0.0;
  EXPECT_THROW(g.validate(), Error);
  g = GainSchedule{};
  g.A = -2.0;
  EXPECT_THROW(g.validate(), Error);
  g = GainSchedule{};
  g.gamma = -0.1;
  EXPECT_THROW(g.validate(), Error);
}

// Spall (1998): A = 0.1 n, 2 h |g0| = snr sd(ybar+ - ybar-), a_0 |g0| = first step.
TEST(CalibrateGains, FollowsSpallsRecipe) {
  GainCalibration c;
  c.iterations = 1000;
  c.noise_sigma = 2.0;
  c.gradient_magnitude = 1.5;
  c.first_step = 0.5;
  c.min_probe = 0.05;
  c.max_probe = 10.0;
  c.packets_per_point = 2;
  const GainSchedule g = calibrate_gains(c);
  EXPECT_DOUBLE_EQ(g.A, 100.0);
  EXPECT_DOUBLE_EQ(g.alpha, 0.602);
  EXPECT_DOUBLE_EQ(g.gamma, 0.101);
  EXPECT_NEAR(2.0 * g.h * c.gradient_magnitude, 3.0 * 2.0 * std::sqrt(2.0 / 2.0), 1e-12);
  EXPECT_NEAR(g.a_k(0) * c.gradient_magnitude, c.first_step, 1e-12);
  // The probe length is bounded by what the caller allows.
  c.max_probe = 1.0;
  EXPECT_DOUBLE_EQ(calibrate_gains(c).h, 1.0);
  c.max_probe = 10.0;
  c.noise_sigma = 0.0;
  EXPECT_DOUBLE_EQ(calibrate_gains(c).h, 0.05);
  c.first_step = 0.0;
  EXPECT_THROW(calibrate_gains(c), Error);
}

// Two sweeps (x and y) with a linear trend plus i.i.d. N(0, sigma^2): the pooled residual variance
// over m - 2 degrees of freedom per leg is unbiased, so its mean over K plans is sigma^2 within 4 s.e.
// (s.e. = sigma^2 sqrt(2 / dof) / sqrt(K), chi-square); a point leg is ignored, a pure trend gives 0.
TEST(SweepNoiseSigma, PooledResidualVarianceIsUnbiased) {
  ProbePlan plan;
  plan.legs.push_back({Eigen::Vector2d(-1, 0), Eigen::Vector2d(1, 0), true, 20});
  plan.legs.push_back({Eigen::Vector2d(0, -1), Eigen::Vector2d(0, 1), true, 20});
  plan.legs.push_back({Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), false, 20});
  const double sigma = 3.0;
  const int m = 20, trials = 400;
  Rng rng(derive_seed(77, 1));
  double sum = 0.0;
  auto observations = [&](double noise) {
    std::vector<Observation> obs;
    for (int l = 0; l < 3; ++l)
      for (int j = 0; j < m; ++j) {
        const double s = -1.0 + 2.0 * j / (m - 1);
        const Eigen::Vector2d at = l == 0 ? Eigen::Vector2d(s, 0.3) : l == 1 ? Eigen::Vector2d(0.3, s) : Eigen::Vector2d(0, 0);
        obs.push_back({l, at, -50.0 + 2.0 * at.x() - 1.5 * at.y() + noise * rng.normal() + (l == 2 ? 40.0 * j : 0.0)});
      }
    return obs;
  };
  for (int t = 0; t < trials; ++t) {
    const double s = sweep_noise_sigma(plan, observations(sigma));
    sum += s * s;
  }
  const double dof = 2.0 * (m - 2), se = sigma * sigma * std::sqrt(2.0 / dof) / std::sqrt(static_cast<double>(trials));
  EXPECT_NEAR(sum / trials, sigma * sigma, 4 * se);
  EXPECT_NEAR(sweep_noise_sigma(plan, observations(0.0)), 0.0, 1e-6);
  ProbePlan points;
  points.legs.push_back(plan.legs[2]);
  EXPECT_TRUE(std::isnan(sweep_noise_sigma(points, observations(sigma))));
}

TEST(GradientMagnitude, NormOfTheMeanOfValidEstimates) {
  std::vector<GradientEstimate> e(3);
  e[0] = {Eigen::Vector2d(1.0, 1.0), 2, true, {}};
  e[1] = {Eigen::Vector2d(3.0, -1.0), 2, true, {}};
  e[2] = {Eigen::Vector2d(100.0, 100.0), 0, false, "skipped"};
  EXPECT_DOUBLE_EQ(gradient_magnitude(e), 2.0);  // |(2, 0)|, not the mean norm
  e[0].valid = e[1].valid = false;
  EXPECT_THROW(gradient_magnitude(e), Error);
}

}  // namespace
}  // namespace rftaxis::optim
