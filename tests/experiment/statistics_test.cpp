// The shared statistics helpers (experiment/statistics.hpp, experiment/sa_rate.hpp) on cases whose
// answers are known in closed form.
#include "rftaxis/experiment/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/sa_rate.hpp"

namespace rftaxis::experiment {
namespace {

TEST(SampleMoments, ClosedFormOnASmallSample) {
  // {0, 0, 0, 4}: mean 1, deviations (-1, -1, -1, 3): s^2 = 12 / 3 = 4, m4 = (1 + 1 + 1 + 81) / 4 = 21.
  const std::vector<double> x{0, 0, 0, 4};
  const SampleMoments m = sample_moments(x);
  EXPECT_EQ(m.count, 4U);
  EXPECT_DOUBLE_EQ(m.mean, 1.0);
  EXPECT_DOUBLE_EQ(m.variance, 4.0);
  EXPECT_DOUBLE_EQ(m.se_mean, 1.0);                            // sqrt(4 / 4)
  EXPECT_DOUBLE_EQ(m.se_var_gauss, 4.0 * std::sqrt(2.0 / 3));  // s^2 sqrt(2 / (N - 1))
  EXPECT_DOUBLE_EQ(m.se_var, std::sqrt((21.0 - 16.0) / 4));    // sqrt((m4 - s^4) / N)
  EXPECT_THROW(sample_moments(std::vector<double>{1.0}), Error);
}

TEST(SuccessRateSeDifference, BinomialFormulaAndFloor) {
  EXPECT_DOUBLE_EQ(success_rate_se_difference(0.5, 100, 0.2, 50), std::sqrt(0.25 / 100 + 0.16 / 50));
  EXPECT_DOUBLE_EQ(success_rate_se_difference(1.0, 10, 0.0, 10), 1e-6);  // both certain: the floor
  EXPECT_THROW(success_rate_se_difference(0.5, 0, 0.5, 10), Error);
  struct Summary {
    std::uint64_t runs, successes;
    double success_rate() const { return static_cast<double>(successes) / static_cast<double>(runs); }
  };
  EXPECT_DOUBLE_EQ(success_rate_se_difference(Summary{100, 50}, Summary{50, 10}),
                   success_rate_se_difference(0.5, 100, 0.2, 50));
}

TEST(OlsSlope, ExactOnALineAndRejectsDegenerateInput) {
  const std::vector<double> x{0, 1, 2, 5}, y{1, 4, 7, 16};  // y = 3 x + 1
  EXPECT_NEAR(ols_slope(x, y), 3.0, 1e-14);
  EXPECT_THROW(ols_slope(std::vector<double>{2, 2}, std::vector<double>{1, 3}), Error);
  EXPECT_THROW(ols_slope(x, std::vector<double>{1, 2}), Error);
}

TEST(SaRate, CheckpointsAreLogSpacedAndIncreasing) {
  const auto ks = log_spaced_checkpoints(200, 2000, 25);
  ASSERT_GE(ks.size(), 2U);
  EXPECT_EQ(ks.front(), 200);
  EXPECT_EQ(ks.back(), 2000);
  for (std::size_t j = 1; j < ks.size(); ++j) EXPECT_GT(ks[j], ks[j - 1]);
  EXPECT_EQ(log_spaced_checkpoints(1, 4, 10), (std::vector<int>{1, 2, 3, 4}));  // duplicates dropped
}

// Without noise the SA is deterministic and the recursion (*) is exact: x_{k+1} = (1 - a_k lambda) x_k
// per component, so every run's |x_k|^2 equals exact_sa_mse, and the jackknife s.e. is zero.
TEST(SaRate, NoiseFreeRunsFollowTheExactRecursion) {
  SaRateOptions o;
  o.sa.gains = optim::GainSchedule{0.5, 5.0, 0.602, 1.0, 0.101};
  o.sa.iterations = 60;
  o.sa.min_packets = 1;
  o.x0 = Eigen::Vector2d(1.0, -2.0);
  o.sigma = 0.0;
  o.lambda = 0.8;
  o.checkpoints = {5, 10, 20, 40, 60};
  o.runs = 3;
  const SaRateResult r = measure_sa_rate(o);
  const std::vector<double> exact = exact_sa_mse(o);
  // By hand at k = 1: a_0 = 0.5 / 6^0.602; s = (1 - 0.8 a_0)^2 (1 + 4).
  const double a0 = 0.5 / std::pow(6.0, 0.602);
  SaRateOptions one = o;
  one.checkpoints = {1, 2};
  EXPECT_NEAR(exact_sa_mse(one)[0], (1 - 0.8 * a0) * (1 - 0.8 * a0) * 5.0, 1e-14);
  for (std::size_t j = 0; j < exact.size(); ++j) {
    EXPECT_NEAR(r.mse[j], exact[j], 1e-12 * exact[j]) << "k " << o.checkpoints[j];
    for (const auto& run : r.squared_error) EXPECT_NEAR(run[j], exact[j], 1e-12 * exact[j]);
  }
  EXPECT_NEAR(r.slope, log_log_slope(o.checkpoints, exact), 1e-9);
  EXPECT_LT(r.slope_se, 1e-9);
  o.checkpoints = {10, 5};
  EXPECT_THROW(measure_sa_rate(o), Error);
}

}  // namespace
}  // namespace rftaxis::experiment
