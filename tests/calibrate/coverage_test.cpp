// Coverage of the calibration's intervals on synthetic surveys drawn from known parameters along a
// robot-like path (tests/calibrate/synthetic_survey.hpp), and recovery of the shadowing sigma, the
// correlation distance d_c and the nugget.
//
// Claims checked, per regime (a 9 m x 7 m room with d_c = 0.75 m; a 20 m x 15 m floor with
// d_c = 1.5 m; 600 stops along 150 m / 300 m of path, one reading per stop, sigma 4 dB, nugget 3 dB),
// each on N = 100 surveys:
//  - the 95 % bootstrap-t intervals of P0 and n cover the truth in 90-99 % of surveys, tested at
//    99 % confidence each way: the one-sided 99 % Clopper-Pearson upper bound of the observed
//    coverage must reach 90 % and its lower bound must not exceed 99 % (X = N covered gives a lower
//    bound 0.01^(1/N) = 0.955). On 400 surveys per regime the coverage was 91.5-92 %: a little below
//    95 %, since the fitted range is low (next item), within the band;
//  - the medians over the surveys of sigma_hat / sigma and nugget_hat / nugget are within 10 % of
//    1, and of d_c_hat / d_c within 25 %, each plus 3 standard errors of the median (the range of a
//    residual semivariogram comes out low, ~0.8 d_c: the fitted trend absorbs part of the field).
// The other intervals are printed for comparison (not asserted): on these revisiting paths the
// path-block bootstrap and plain OLS are far too narrow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "../seek/testing_seed.hpp"
#include "rftaxis/calibrate/correlated_fit.hpp"
#include "rftaxis/calibrate/intervals.hpp"
#include "rftaxis/calibrate/law_fit.hpp"
#include "synthetic_survey.hpp"

namespace rftaxis::calibrate {
namespace {

// P(Bin(n, p) >= x), by summing the upper tail.
double upper_tail(int n, double p, int x) {
  double sum = 0.0;
  for (int k = x; k <= n; ++k) sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                                               k * std::log(p) + (n - k) * std::log1p(-p));
  return sum;
}
// One-sided (1 - alpha) Clopper-Pearson bounds of a binomial proportion (bisection): the lower bound
// is the p with P(Bin(n, p) >= x) = alpha, the upper the p with P(Bin(n, p) <= x) = alpha.
double clopper_pearson_upper(int x, int n, double alpha) {
  if (x == n) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (1.0 - upper_tail(n, mid, x + 1) < alpha ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}
double clopper_pearson_lower(int x, int n, double alpha) {
  if (x == 0) return 0.0;
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (upper_tail(n, mid, x) < alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Regime {
  const char* name;
  Vec2 room;
  double correlation_m, path_m;
  Vec3 node;
};

void check_regime(const Regime& regime, std::uint64_t seed) {
  const int surveys = std::getenv("SURVEYS") ? std::atoi(std::getenv("SURVEYS")) : 100;
  testing::Truth truth;
  truth.correlation_m = regime.correlation_m;
  testing::PathSpec ps;
  ps.hi = regime.room;
  ps.length_m = std::getenv("PATHM") ? std::atof(std::getenv("PATHM")) : regime.path_m;
  ps.step_m = regime.path_m / 600.0;
  const double values[2] = {truth.p0_dbm, truth.exponent};
  int covered[2] = {}, covered_normal[2] = {}, covered_blocks[2] = {}, covered_ols[2] = {};
  std::vector<double> sigma, range, nugget;
  for (int k = 0; k < surveys; ++k) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(k)));
    const auto stops = testing::robot_path(ps, rng);
    const Survey s = testing::synthetic_survey(stops, {regime.node}, truth, 1, rng);
    CorrelatedFitOptions o;
    o.semivariogram = {0.2, std::getenv("MAXLAG") ? std::atof(std::getenv("MAXLAG")) : 0.0};
    o.bootstrap_resamples = 200;
    const CorrelatedRegression reg(node_problem(s.nodes[0], {}), o);
    const CorrelatedFit fit = reg.fit(rng());
    const auto& m = fit.models[0];
    sigma.push_back(m.sigma_db() / truth.sigma_db);
    range.push_back(m.range_m / truth.correlation_m);
    nugget.push_back(m.nugget_sd_db() / truth.nugget_sd_db);
    BootstrapOptions bo;
    bo.block_m = std::clamp(10.0 * m.range_m, 1.0, s.path_length_m / 10.0);
    bo.resamples = 400;
    const auto blocks = block_bootstrap(reg.problem(), bo, rng);
    const auto ols_iid = normal_intervals(fit.ols.beta, fit.ols.iid_covariance, 0.95);
    for (int q = 0; q < 2; ++q) {
      covered[q] += fit.intervals[static_cast<std::size_t>(q)].contains(values[q]);
      covered_normal[q] += fit.normal[static_cast<std::size_t>(q)].contains(values[q]);
      covered_blocks[q] += blocks.intervals[static_cast<std::size_t>(q)].contains(values[q]);
      covered_ols[q] += ols_iid[static_cast<std::size_t>(q)].contains(values[q]);
    }
  }
  const char* names[2] = {"P0", "n"};
  for (int q = 0; q < 2; ++q) {
    std::printf("%s %s: bootstrap-t %d/%d, normal %d, path blocks %d, OLS iid %d\n", regime.name, names[q], covered[q],
                surveys, covered_normal[q], covered_blocks[q], covered_ols[q]);
    EXPECT_GE(clopper_pearson_upper(covered[q], surveys, 0.01), 0.90) << regime.name << " " << names[q];
    EXPECT_LE(clopper_pearson_lower(covered[q], surveys, 0.01), 0.99) << regime.name << " " << names[q];
  }
  auto median = [](const std::vector<double>& v) { return quantile(v, 0.5); };
  // s.e. of a sample median, 1.253 sd / sqrt(N), with the sd from the interquartile range / 1.349.
  auto se_median = [&](const std::vector<double>& v) {
    return 1.253 * (quantile(v, 0.75) - quantile(v, 0.25)) / 1.349 / std::sqrt(static_cast<double>(v.size()));
  };
  std::printf("%s: median sigma ratio %.3f (se %.3f), d_c ratio %.3f (se %.3f), nugget ratio %.3f (se %.3f)\n", regime.name,
              median(sigma), se_median(sigma), median(range), se_median(range), median(nugget), se_median(nugget));
  EXPECT_NEAR(median(sigma), 1.0, 0.10 + 3 * se_median(sigma)) << regime.name;
  EXPECT_NEAR(median(range), 1.0, 0.25 + 3 * se_median(range)) << regime.name;
  EXPECT_NEAR(median(nugget), 1.0, 0.10 + 3 * se_median(nugget)) << regime.name;
}

TEST(Coverage, ClopperPearsonBoundsAreRight) {
  EXPECT_NEAR(clopper_pearson_lower(100, 100, 0.01), std::pow(0.01, 1.0 / 100), 1e-9);
  EXPECT_NEAR(clopper_pearson_upper(0, 100, 0.01), 1.0 - std::pow(0.01, 1.0 / 100), 1e-9);
  // P(Bin(100, p) <= 85) = 0.01 at the upper bound: check by the tail.
  EXPECT_NEAR(1.0 - upper_tail(100, clopper_pearson_upper(85, 100, 0.01), 86), 0.01, 1e-6);
  EXPECT_NEAR(upper_tail(10, 0.5, 0), 1.0, 1e-12);
}

TEST(Coverage, RoomOfNineBySevenMetres) {
  check_regime({"room", Vec2(9, 7), 0.75, 150.0, Vec3(3, 2.5, 2.0)}, rftaxis::testing::testing_seed(42));
}

TEST(Coverage, FloorOfTwentyByFifteenMetres) {
  check_regime({"floor", Vec2(20, 15), 1.5, 300.0, Vec3(7, 5, 2.0)}, rftaxis::testing::testing_seed(43));
}

}  // namespace
}  // namespace rftaxis::calibrate
