// Gradient estimators against their textbook moments. Tolerances: k standard errors, with the
// standard error computed from the data (or from theory) in the test.
#include "rftaxis/core/error.hpp"
#include "rftaxis/optim/estimator.hpp"
#include "rftaxis/optim/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rftaxis/experiment/statistics.hpp"

namespace rftaxis::optim {
namespace {

using experiment::sample_moments;

constexpr double kSe = 4.0;  // standard errors allowed; two-sided P(|Z| > 4) = 6e-5 per check

/// f(x) = c'x + sigma z.
struct NoisyLinear {
  Eigen::VectorXd c;
  double sigma;
  double operator()(const Eigen::VectorXd& x, Rng& rng) const {
    return c.dot(x) + sigma * rng.normal();
  }
};

/// N gradient estimates at x = 0, component by component.
template <class E>
std::vector<std::vector<double>> draw(const E& est, const NoisyLinear& f, double h, int n,
                                      std::uint64_t seed) {
  Rng rng(seed);
  const auto p = static_cast<int>(f.c.size());
  std::vector<std::vector<double>> g(p);
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  for (int r = 0; r < n; ++r) {
    const ProbePlan plan = est.plan(p, h, rng);
    const auto obs = sample_plan(f, x, plan, rng);
    const GradientEstimate e = est.estimate(plan, obs);
    EXPECT_TRUE(e.valid) << e.reason;
    for (int i = 0; i < p; ++i) g[i].push_back(e.gradient(i));
  }
  return g;
}

// Central differences on a linear function are exact in mean, and g_i is Gaussian with
// variance sigma^2 / (2 n h^2) (difference of two means of n iid N(., sigma^2), over 2h).
TEST(CentralDifference, MeanAndVarianceMatchTheory) {
  const NoisyLinear f{Eigen::Vector3d(1.0, -2.0, 0.5), 2.0};
  const double h = 0.5;
  const int n = 4, reps = 4000;
  const CentralDifference est{n};
  const auto g = draw(est, f, h, reps, 11);
  const double var = f.sigma * f.sigma / (2.0 * n * h * h);
  for (int i = 0; i < 3; ++i) {
    const auto m = sample_moments(g[i]);
    const double se_mean = std::sqrt(var / reps);
    const double se_var = var * std::sqrt(2.0 / (reps - 1));  // Gaussian s.e. of s^2
    EXPECT_NEAR(m.mean, f.c(i), kSe * se_mean) << "component " << i;
    EXPECT_NEAR(m.variance, var, kSe * se_var) << "component " << i;
  }
}

TEST(CentralDifference, PlanHas2pPointProbes) {
  Rng rng(1);
  const ProbePlan plan = CentralDifference{3}.plan(2, 0.25, rng);
  ASSERT_EQ(plan.legs.size(), 4u);
  EXPECT_EQ(plan.legs[0].packets, 3);
  EXPECT_FALSE(plan.legs[1].sweep);
  EXPECT_DOUBLE_EQ(plan.legs[2].from(1), 0.25);
  EXPECT_DOUBLE_EQ(plan.legs[3].from(1), -0.25);
  EXPECT_EQ(plan.direction.size(), 0);
}

// Bias of the central difference: (f(x+h) - f(x-h))/(2h) - f'(x) = h^2 f'''/6 + h^4 f^(5)/120 + ...
// On the path-loss shape f(x) = -10 n log10|x| = -K ln|x| (K = 10 n / ln 10), along the axis at
// distance r: f' = -K/r, f''' = -2K/r^3, f^(5) = -24K/r^5, so
//   bias(h) = h^2 f'''/6 (1 + q h^2 + O(h^4)),  q = (f^(5)/120)/(f'''/6) = 0.6 / r^2,
//   bias(h)/bias(h/2) = 4 (1 + q h^2)/(1 + q h^2/4) ~= 4 (1 + 0.75 q h^2).
// The tolerances below are 2x these leading corrections (no noise; round-off is ~1e-12 of it).
TEST(CentralDifference, BiasScalesAsHSquaredWithThirdDerivative) {
  const double n_exp = 3.0, r = 5.0;
  const double K = 10.0 * n_exp / std::log(10.0);
  const auto f = [&](const Eigen::VectorXd& x, Rng&) { return -10.0 * n_exp * std::log10(x.norm()); };
  const Eigen::Vector2d x(r, 0.0);
  const double df = -K / r, d3f = -2.0 * K / (r * r * r);
  const double q = 0.6 / (r * r);
  Rng rng(3);
  const auto bias = [&](double h) {
    const CentralDifference est{1};
    const ProbePlan plan = est.plan(2, h, rng);
    const auto obs = sample_plan(f, x, plan, rng);
    const GradientEstimate e = est.estimate(plan, obs);
    EXPECT_TRUE(e.valid);
    EXPECT_NEAR(e.gradient(1), 0.0, 1e-12);  // symmetric across the axis: exact
    return e.gradient(0) - df;
  };
  for (const double h : {0.8, 0.4, 0.2}) {
    const double ratio = bias(h) / bias(h / 2.0);
    EXPECT_NEAR(ratio, 4.0, 2.0 * 4.0 * 0.75 * q * h * h) << "h = " << h;
  }
  const double h = 0.05;
  EXPECT_NEAR(bias(h) / (h * h) / (d3f / 6.0), 1.0, 2.0 * q * h * h + 1e-9);
}

// Linear fit over m evenly spaced packets on [-h, h]: slope variance sigma^2 / S_dd with
// S_dd = h^2 m (m + 1) / (3 (m - 1)); the slope is Gaussian, unbiased on a linear function.
TEST(LinearFit, SlopeVarianceMatchesLeastSquaresTheory) {
  const NoisyLinear f{Eigen::Vector2d(0.7, -1.3), 1.5};
  const double h = 0.8;
  const int m = 11, reps = 4000;
  const LinearFit est{m};
  const auto g = draw(est, f, h, reps, 12);
  const double sdd = h * h * m * (m + 1.0) / (3.0 * (m - 1.0));
  const double var = f.sigma * f.sigma / sdd;
  for (int i = 0; i < 2; ++i) {
    const auto mo = sample_moments(g[i]);
    EXPECT_NEAR(mo.mean, f.c(i), kSe * std::sqrt(var / reps));
    EXPECT_NEAR(mo.variance, var, kSe * var * std::sqrt(2.0 / (reps - 1)));
  }
}

// The fit must use the offsets odometry reports, not the nominal ones: with irregular offsets
// and no noise the slope of a linear function is recovered exactly; nominal spacing would not.
TEST(LinearFit, UsesReportedOffsets) {
  const Eigen::Vector2d c(2.0, -1.0);
  Rng rng(5);
  const ProbePlan plan = LinearFit{5}.plan(2, 1.0, rng);
  std::vector<Observation> obs;
  const double along[] = {-0.9, -0.7, -0.1, 0.3, 1.2};  // uneven; a wobble across the axis
  for (int leg = 0; leg < 2; ++leg) {
    for (int j = 0; j < 5; ++j) {
      Eigen::Vector2d off = Eigen::Vector2d::Zero();
      off(leg) = along[j];
      obs.push_back(Observation{leg, off, c.dot(off) + 10.0});
    }
  }
  const GradientEstimate e = LinearFit{}.estimate(plan, obs);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.gradient(0), 2.0, 1e-12);
  EXPECT_NEAR(e.gradient(1), -1.0, 1e-12);
  EXPECT_EQ(e.packets, 10);
}

// SPSA on f = c'x + noise: g_i = c_i + sum_{j!=i} c_j Delta_j/Delta_i + noise/(2 h Delta_i):
// E g_i = c_i, Var g_i = sum_{j!=i} c_j^2 + sigma^2/(2 n h^2). Not Gaussian: the s.e. of the
// sample variance uses the sample fourth moment.
TEST(Spsa, UnbiasedWithDerivedVarianceOnLinear) {
  Eigen::Vector4d c(1.0, -2.0, 0.5, 3.0);
  const NoisyLinear f{c, 0.5};
  const double h = 0.2;
  const int n = 2, reps = 20000;
  const auto g = draw(Spsa{n}, f, h, reps, 13);
  for (int i = 0; i < 4; ++i) {
    const double var = c.squaredNorm() - c(i) * c(i) + f.sigma * f.sigma / (2.0 * n * h * h);
    const auto m = sample_moments(g[i]);
    EXPECT_NEAR(m.mean, c(i), kSe * std::sqrt(var / reps)) << i;
    EXPECT_NEAR(m.variance, var, kSe * m.se_var) << i;
  }
}

// RDSA: g = p d (d'c) + p d noise/(2h); E[d d'] = I/p gives E g = c. With E d_i^4 = 3/(p(p+2)),
// E d_i^2 d_j^2 = 1/(p(p+2)): Var g_i = p (|c|^2 + 2 c_i^2)/(p + 2) - c_i^2 + p sigma^2/(2 n h^2).
TEST(Rdsa, UnbiasedWithDerivedVarianceOnLinear) {
  Eigen::Vector3d c(1.0, -2.0, 0.5);
  const NoisyLinear f{c, 0.3};
  const double h = 0.25, p = 3.0;
  const int n = 1, reps = 20000;
  const auto g = draw(Rdsa{n}, f, h, reps, 14);
  for (int i = 0; i < 3; ++i) {
    const double var = p * (c.squaredNorm() + 2.0 * c(i) * c(i)) / (p + 2.0) - c(i) * c(i) +
                       p * f.sigma * f.sigma / (2.0 * n * h * h);
    const auto m = sample_moments(g[i]);
    EXPECT_NEAR(m.mean, c(i), kSe * std::sqrt(var / reps)) << i;
    EXPECT_NEAR(m.variance, var, kSe * m.se_var) << i;
  }
}

TEST(Rdsa, DirectionIsUnit) {
  Rng rng(2);
  for (int r = 0; r < 100; ++r) {
    EXPECT_NEAR(Rdsa{}.plan(5, 1.0, rng).direction.norm(), 1.0, 1e-12);
  }
}

TEST(Estimators, TooFewPacketsAreInvalid) {
  Rng rng(4);
  const Eigen::Vector2d z = Eigen::Vector2d::Zero();
  // A point probe with no observation.
  const ProbePlan cd = CentralDifference{}.plan(2, 0.1, rng);
  std::vector<Observation> obs = {{0, z, 1.0}, {1, z, 1.0}, {2, z, 1.0}};
  GradientEstimate e = CentralDifference{}.estimate(cd, obs);
  EXPECT_FALSE(e.valid);
  EXPECT_FALSE(e.reason.empty());
  // A sweep with 2 observations.
  const ProbePlan lf = LinearFit{}.plan(1, 0.1, rng);
  const Eigen::VectorXd a = Eigen::VectorXd::Constant(1, -0.1), b = Eigen::VectorXd::Constant(1, 0.1);
  std::vector<Observation> two = {{0, a, 1.0}, {0, b, 2.0}};
  EXPECT_FALSE(LinearFit{}.estimate(lf, two).valid);
  two.push_back({0, b, 2.0});
  EXPECT_TRUE(LinearFit{}.estimate(lf, two).valid);
  // A sweep with no spread along its axis.
  std::vector<Observation> still = {{0, a, 1.0}, {0, a, 2.0}, {0, a, 3.0}};
  EXPECT_FALSE(LinearFit{}.estimate(lf, still).valid);
  // An observation naming a leg outside the plan.
  const ProbePlan sp = Spsa{}.plan(2, 0.1, rng);
  std::vector<Observation> bad = {{0, z, 1.0}, {1, z, 1.0}, {7, z, 1.0}};
  EXPECT_FALSE(Spsa{}.estimate(sp, bad).valid);
  EXPECT_FALSE(Rdsa{}.estimate(sp, std::span<const Observation>{}).valid);
}

TEST(Estimators, VariantDispatchAndFactory) {
  const Estimator e = make_estimator("spsa", 3);
  EXPECT_EQ(name(e), "spsa");
  EXPECT_EQ(std::get<Spsa>(e).packets_per_point, 3);
  Rng rng(9);
  EXPECT_EQ(plan(e, 4, 0.5, rng).legs.size(), 2u);
  EXPECT_EQ(name(make_estimator("linear_fit", 10)), "linear_fit");
  EXPECT_THROW(make_estimator("newton", 1), Error);
  EXPECT_THROW(make_estimator("linear_fit", 2), Error);
  EXPECT_THROW(make_estimator("rdsa", 0), Error);
}

// Same seed, same plan and estimate bit for bit.
TEST(Estimators, Reproducible) {
  const NoisyLinear f{Eigen::Vector3d(1, 2, 3), 1.0};
  const auto a = draw(Rdsa{}, f, 0.1, 50, 77), b = draw(Rdsa{}, f, 0.1, 50, 77);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace rftaxis::optim
