// Coverage of the calibration's intervals on synthetic surveys drawn from known parameters along a
// robot-like path (tests/calibrate/synthetic_survey.hpp), and recovery of the shadowing sigma, the
// correlation distance d_c and the nugget.
//
// Claims checked, per regime (a 9 m x 7 m room with d_c = 0.75 m; a 20 m x 15 m floor with
// d_c = 1.5 m; 600 stops along 150 m / 300 m of path, one reading per stop, sigma 4 dB, nugget 3 dB),
// each on N = kSurveys = 460 surveys:
//  - the 95 % bootstrap-t intervals of P0 and n cover the truth in 90-99 % of surveys (docs/calibrate.md),
//    each side tested at 99 % confidence: the one-sided 99 % Clopper-Pearson upper bound of the
//    observed coverage must reach 90 % (else the coverage is below 90 % at 99 % confidence), and its
//    one-sided 99 % lower bound must not exceed 99 % (else it is above 99 %). The upper side can fail
//    only when N >= 459: X = N covered gives the lower bound 0.01^(1/N), which exceeds 0.99 from
//    N = 459 on (at N = 100 it is 0.955, and every count passed). Coverage.BandCheckCanFailBothWays
//    checks that the check at this N rejects 100 % and 82 % and accepts 92 %. On 400 surveys per
//    regime the coverage was 91.5-92 %: a little below 95 %, since the fitted range is low (next
//    item), within the band;
//  - the medians over the surveys of sigma_hat / sigma and nugget_hat / nugget are within 10 % of
//    1, and of d_c_hat / d_c within 25 %, each plus 3 standard errors of the median (the range of a
//    residual semivariogram comes out low, ~0.8 d_c: the fitted trend absorbs part of the field).
// The other intervals are printed for comparison (not asserted): on these revisiting paths the
// path-block bootstrap and plain OLS are far too narrow.
// Nothing here is read from the environment but RFTAXIS_TEST_SEED (testing_seed.hpp): the number of
// surveys, the path and the lags are those of the claims. The surveys run on all hardware threads,
// each from its own seed, so the counts do not depend on the number of threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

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

// The band the docs state for a 95 % interval, and the confidence of each side's test.
constexpr int kSurveys = 460;
constexpr double kBandLow = 0.90, kBandHigh = 0.99, kSideAlpha = 0.01;

// Empty when `covered` of `n` intervals is consistent with a coverage in [kBandLow, kBandHigh] at
// 1 - kSideAlpha confidence on each side; otherwise which side is violated and by which bound.
std::string band_violation(int covered, int n) {
  const double upper = clopper_pearson_upper(covered, n, kSideAlpha);
  const double lower = clopper_pearson_lower(covered, n, kSideAlpha);
  char text[160];
  if (upper < kBandLow) {
    std::snprintf(text, sizeof text, "coverage %d/%d below %.0f %%: its 99 %% upper bound is %.4f", covered, n,
                  100 * kBandLow, upper);
    return text;
  }
  if (lower > kBandHigh) {
    std::snprintf(text, sizeof text, "coverage %d/%d above %.0f %%: its 99 %% lower bound is %.4f", covered, n,
                  100 * kBandHigh, lower);
    return text;
  }
  return "";
}

struct Regime {
  const char* name;
  Vec2 room;
  double correlation_m, path_m;
  Vec3 node;
};

// What one survey gives: whether each interval of (P0, n) covers the truth, and the ratios.
struct SurveyResult {
  bool covered[2] = {}, covered_normal[2] = {}, covered_blocks[2] = {}, covered_ols[2] = {};
  double sigma = 0, range = 0, nugget = 0;
};

SurveyResult one_survey(const Regime& regime, std::uint64_t seed, int k) {
  testing::Truth truth;
  truth.correlation_m = regime.correlation_m;
  testing::PathSpec ps;
  ps.hi = regime.room;
  ps.length_m = regime.path_m;
  ps.step_m = regime.path_m / 600.0;
  const double values[2] = {truth.p0_dbm, truth.exponent};
  Rng rng(derive_seed(seed, static_cast<std::uint64_t>(k)));
  const auto stops = testing::robot_path(ps, rng);
  const Survey s = testing::synthetic_survey(stops, {regime.node}, truth, 1, rng);
  CorrelatedFitOptions o;
  o.semivariogram = {0.2, 0.0};
  o.bootstrap_resamples = 200;
  const CorrelatedRegression reg(node_problem(s.nodes[0], {}), o);
  const CorrelatedFit fit = reg.fit(rng());
  const auto& m = fit.models[0];
  SurveyResult r;
  r.sigma = m.sigma_db() / truth.sigma_db;
  r.range = m.range_m / truth.correlation_m;
  r.nugget = m.nugget_sd_db() / truth.nugget_sd_db;
  BootstrapOptions bo;
  bo.block_m = std::clamp(10.0 * m.range_m, 1.0, s.path_length_m / 10.0);
  bo.resamples = 400;
  const auto blocks = block_bootstrap(reg.problem(), bo, rng);
  const auto ols_iid = normal_intervals(fit.ols.beta, fit.ols.iid_covariance, 0.95);
  for (int q = 0; q < 2; ++q) {
    const auto i = static_cast<std::size_t>(q);
    r.covered[q] = fit.intervals[i].contains(values[q]);
    r.covered_normal[q] = fit.normal[i].contains(values[q]);
    r.covered_blocks[q] = blocks.intervals[i].contains(values[q]);
    r.covered_ols[q] = ols_iid[i].contains(values[q]);
  }
  return r;
}

void check_regime(const Regime& regime, std::uint64_t seed) {
  const int surveys = kSurveys;
  std::vector<SurveyResult> results(static_cast<std::size_t>(surveys));
  std::atomic<int> next{0};
  std::vector<std::thread> workers(std::max(1u, std::thread::hardware_concurrency()));
  for (auto& w : workers)
    w = std::thread([&] {
      for (int k = next++; k < surveys; k = next++) results[static_cast<std::size_t>(k)] = one_survey(regime, seed, k);
    });
  for (auto& w : workers) w.join();
  int covered[2] = {}, covered_normal[2] = {}, covered_blocks[2] = {}, covered_ols[2] = {};
  std::vector<double> sigma, range, nugget;
  for (const auto& r : results) {
    sigma.push_back(r.sigma);
    range.push_back(r.range);
    nugget.push_back(r.nugget);
    for (int q = 0; q < 2; ++q) {
      covered[q] += r.covered[q];
      covered_normal[q] += r.covered_normal[q];
      covered_blocks[q] += r.covered_blocks[q];
      covered_ols[q] += r.covered_ols[q];
    }
  }
  const char* names[2] = {"P0", "n"};
  for (int q = 0; q < 2; ++q) {
    std::printf("%s %s: bootstrap-t %d/%d, normal %d, path blocks %d, OLS iid %d\n", regime.name, names[q], covered[q],
                surveys, covered_normal[q], covered_blocks[q], covered_ols[q]);
    EXPECT_EQ(band_violation(covered[q], surveys), "") << regime.name << " " << names[q];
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

// The band check at the N the regimes use can fail on either side: all covered (100 %) is above
// 99 %, 82 % is below 90 %; 92 % (what 400 surveys gave) is inside. At N = 100 the first two passed.
TEST(Coverage, BandCheckCanFailBothWays) {
  EXPECT_NE(band_violation(kSurveys, kSurveys), "");
  EXPECT_NE(band_violation(static_cast<int>(0.82 * kSurveys), kSurveys), "");
  EXPECT_EQ(band_violation(static_cast<int>(0.92 * kSurveys), kSurveys), "");
  EXPECT_EQ(band_violation(static_cast<int>(0.95 * kSurveys), kSurveys), "");
  // The smallest N at which the upper side can fail: 0.01^(1/N) > 0.99.
  EXPECT_GE(kSurveys, static_cast<int>(std::ceil(std::log(kSideAlpha) / std::log(kBandHigh))));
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
