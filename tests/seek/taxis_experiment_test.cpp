// The paper's claims, as Monte Carlo experiments with fixed seeds. Comparisons of success rates use
// the binomial standard error of the difference, s.e. = sqrt(p1 q1 / n + p2 q2 / n): a claim holds
// when the difference exceeds 3 s.e. (one-sided, ~0.1 % false alarm if the rates were equal).
#include <gtest/gtest.h>

#include "testing_seed.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/statistics.hpp"

namespace rftaxis::experiment {
namespace {

using rftaxis::testing::testing_seed;

Scenario room(const std::vector<Override>& overrides) {
  return load_scenario(std::filesystem::path(RFTAXIS_SOURCE_DIR) / "tests/data/scenarios/multipath_room.yaml",
                       overrides);
}

MonteCarloSummary run(const Scenario& s, std::uint64_t runs, int threads = 2) {
  MonteCarloOptions o;
  o.runs = runs;
  o.seed = s.seed;
  o.threads = threads;
  return run_monte_carlo(s, o);
}

constexpr std::uint64_t kRuns = 80;

// Ground robot, strong multipath: the fading is a fixed bias at each probe point, which naive
// central differences cannot average away; the linear fit over a sweep of several wavelengths does.
TEST(TaxisExperiment, GroundMultipathNaiveDoesWorseThanLinearFit) {
  const auto naive = run(room({{"taxis.estimator", "central_difference"}}), kRuns);
  const auto fit = run(room({{"taxis.estimator", "linear_fit"}}), kRuns);
  EXPECT_GT(fit.success_rate() - naive.success_rate(), 3 * success_rate_se_difference(fit, naive))
      << "naive " << naive.success_rate() << ", linear fit " << fit.success_rate();
  EXPECT_LT(fit.final_error_m.median(), naive.final_error_m.median());
}

// Flying robot with hover jitter > lambda: fading becomes noise that n packets average, so naive
// central differences work again — markedly better than on the ground, and not worse than the fit.
TEST(TaxisExperiment, FlyingJitterMakesNaiveWorkAgain) {
  const auto ground = run(room({{"taxis.estimator", "central_difference"}}), kRuns);
  const auto flying = run(room({{"taxis.estimator", "central_difference"},
                                {"robot.platform", "flying"},
                                {"robot.hover_jitter_m", "0.2"}}),
                          kRuns);
  const auto flying_fit = run(room({{"taxis.estimator", "linear_fit"},
                                    {"robot.platform", "flying"},
                                    {"robot.hover_jitter_m", "0.2"}}),
                              kRuns);
  EXPECT_GT(flying.success_rate() - ground.success_rate(), 3 * success_rate_se_difference(flying, ground))
      << "ground " << ground.success_rate() << ", flying " << flying.success_rate();
  EXPECT_GT(flying.success_rate() - flying_fit.success_rate(), -3 * success_rate_se_difference(flying, flying_fit));
}

// Bridging two equal nodes with no fading: the robot ends near the midpoint (equal signal, max sum).
// Noise 2 dB, so the tolerance is the success radius; the median must be well inside it.
TEST(TaxisExperiment, BridgeEndsNearTheEqualSignalMaxSumPoint) {
  Scenario s = room({{"radio.fading.model", "none"}, {"taxis.estimator", "linear_fit"}, {"taxis.iterations", "80"}});
  s.channel.nodes = {{"a", Vec3(2, 7, 0), 20.0}, {"b", Vec3(12, 7, 0), 20.0}};
  s.robot.start = Vec3(6, 2, 0);
  s.objective = {ObjectiveSpec::Kind::kBridge, {"a", "b"}};
  const auto m = run(s, 40);
  EXPECT_LT(m.final_error_m.median(), 0.5 * s.success_radius_m) << "median final error " << m.final_error_m.median();
  EXPECT_GE(m.success_rate(), 0.8);
}

// Same seed, 1 vs 2 threads: bit-identical statistics and per-episode results.
TEST(TaxisExperiment, SameSeedSameResultsWhateverTheThreadCount) {
  const Scenario s = room({{"taxis.algorithm", "spsa"}});
  std::vector<EpisodeResult> one, two;
  MonteCarloOptions o;
  o.runs = 12;
  o.seed = 99;
  o.threads = 1;
  o.on_result = [&](const EpisodeResult& r) { one.push_back(r); };
  const auto a = run_monte_carlo(s, o);
  o.threads = 2;
  o.on_result = [&](const EpisodeResult& r) { two.push_back(r); };
  const auto b = run_monte_carlo(s, o);
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].final_error_m, two[i].final_error_m);
    EXPECT_EQ(one[i].path_length_m, two[i].path_length_m);
    EXPECT_EQ(one[i].packets, two[i].packets);
  }
  EXPECT_EQ(a.final_error_m.median(), b.final_error_m.median());
  EXPECT_EQ(a.reach_ratio.quantile(0.9), b.reach_ratio.quantile(0.9));
}

// Chemotaxis baseline climbs: in free space without fading it ends nearer the node than a random
// walk with the same move budget (the same scenario with the node silent: every reading is NaN, so
// every run tumbles: the same run length, bounds and number of moves, uniformly random headings).
// The mean final distances differ by more than 3 standard errors of their difference
// (independent episodes: se^2 = s1^2/n1 + s2^2/n2; one-sided, ~0.1 % false alarm if equal).
std::vector<double> final_errors(const Scenario& s, std::uint64_t runs, std::uint64_t seed) {
  std::vector<double> out;
  MonteCarloOptions o;
  o.runs = runs;
  o.seed = seed;
  o.threads = 2;
  o.on_result = [&](const EpisodeResult& r) { out.push_back(r.final_error_m); };
  run_monte_carlo(s, o);
  return out;
}

TEST(TaxisExperiment, ChemotaxisGetsCloser) {
  const Scenario chemo = room({{"radio.fading.model", "none"}, {"taxis.algorithm", "chemotaxis"}});
  Scenario walk = chemo;
  ASSERT_EQ(walk.channel.nodes.size(), 1U);
  walk.channel.nodes[0].tx_power_dbm = -300.0;  // never above the -95 dBm sensitivity: never heard
  const std::uint64_t n = 40;
  const auto c = sample_moments(final_errors(chemo, n, chemo.seed));
  const auto w = sample_moments(final_errors(walk, n, chemo.seed));
  const double se = std::sqrt(c.se_mean * c.se_mean + w.se_mean * w.se_mean);
  EXPECT_GT(w.mean - c.mean, 3 * se) << "chemotaxis " << c.mean << " m, random walk " << w.mean << " m from the node";
  const double start = (Vec3(3, 4, 0) - Vec3(9, 9, 0)).norm();
  EXPECT_LT(c.mean + 3 * c.se_mean, start) << "chemotaxis did not get closer than its start";
}

// Issue 6: a robot that keeps driving and fits a plane to every packet on its recent path reaches
// the node on a much shorter path than the paper's FDSA (reach ratio), and is not less successful.
TEST(TaxisExperiment, ContinuousReachesSoonerThanFdsa) {
  const auto fdsa = run(room({{"taxis.estimator", "linear_fit"}}), 40);
  const auto continuous = run(room({{"taxis.algorithm", "continuous"}}), 40);
  EXPECT_LT(continuous.reach_ratio.median(), 0.5 * fdsa.reach_ratio.median());
  EXPECT_LT(continuous.path_ratio.median(), 0.5 * fdsa.path_ratio.median());
  EXPECT_GT(continuous.success_rate() - fdsa.success_rate(), -3 * success_rate_se_difference(continuous, fdsa))
      << "continuous " << continuous.success_rate() << ", fdsa/linear_fit " << fdsa.success_rate();
}

// Issue 6, the peak check: in the office (walls, shadowing sigma 2 dB) some worlds have a local
// peak that traps even a perfect, noise-free steepest ascent from the start (the local-ascent
// ceiling). A node is a sharp peak, a shadowing bump is not: rejecting flat peaks and escaping lets
// continuous taxis beat that ceiling, and beat itself without the check, with far fewer false
// arrivals. Differences against 3 binomial s.e. (the ceiling is a rate over the same worlds). A 3 m
// window (not the default 6 m) climbs the shadowing bumps more readily, which is where the check
// matters most: with 6 m windows fewer false peaks are declared in the first place.
TEST(TaxisExperiment, ContinuousPeakCheckEscapesLocalPeaks) {
  auto office = [](const std::string& prominence) {
    return load_scenario(std::filesystem::path(RFTAXIS_SOURCE_DIR) / "examples/office.yaml",
                         {{"taxis.algorithm", "continuous"},
                          {"taxis.continuous.window_m", "3"},
                          {"taxis.continuous.min_prominence_db", prominence}});
  };
  const auto checked = run(office("6"), 100), unchecked = run(office("0"), 100);
  const double n = 100, p = checked.success_rate(), ceiling = checked.fraction(checked.ascent_reaches);
  EXPECT_EQ(checked.ascent_reaches, unchecked.ascent_reaches);  // same worlds
  EXPECT_GT(p - ceiling, 3 * std::sqrt(p * (1 - p) / n + ceiling * (1 - ceiling) / n))
      << "success " << p << ", local-ascent ceiling " << ceiling;
  EXPECT_GT(p - unchecked.success_rate(), 3 * success_rate_se_difference(checked, unchecked));
  auto false_rate = [](const MonteCarloSummary& m) {
    return static_cast<double>(m.false_arrivals) / static_cast<double>(std::max<std::uint64_t>(m.arrivals, 1));
  };
  const double f1 = false_rate(checked), f0 = false_rate(unchecked);
  EXPECT_GT(f0 - f1, 3 * std::sqrt(f1 * (1 - f1) / static_cast<double>(checked.arrivals) +
                                   f0 * (1 - f0) / static_cast<double>(unchecked.arrivals)))
      << "false arrivals " << f1 << " with the check, " << f0 << " without";
}

// The estimate: the orbit's centroid sits on the up-slope edge of the flat part of the field
// near the node (here ns-3's flat top inside d0 = 1 m; the shadowing tilt puts the orbit there).
// Fitting a log-distance law with the robot's own soft-core model (never the world's d0) to what
// was heard around the peak (seek::fit_log_distance_peak) removes that bias. The fit changes only
// what is reported, so the two runs are paired episode by episode, and McNemar's test applies: of
// the episodes where exactly one estimate lies within r/2, the fit's must exceed the centroid's by 3
// s.d. of Bin(b + c, 1/2), on 300 episodes (150 until issue 25: sliding along walls instead of
// following them leaves the fit's lead smaller, fit only 63-84 against centroid only 16-21 on
// seeds 1-4 and 21, and 150 episodes no longer showed it at 3 s.d. on 2 of those 5 seeds). The old design target (95 % within r/2) held only with the fit handed the
// world's d0; with the robot's own model the rate is about 0.92 (docs/continuous.md), so it is
// recorded, not asserted (a binomial test against 0.95 failed on 1 of 5 seeds, rightly).
TEST(TaxisExperiment, ContinuousPeakFitPutsTheEstimateOnTheNode) {
  auto office = [](const std::string& fit) {
    return load_scenario(std::filesystem::path(RFTAXIS_SOURCE_DIR) / "examples/office.yaml",
                         {{"taxis.algorithm", "continuous"}, {"taxis.continuous.fit_peak", fit}});
  };
  const std::uint64_t n = 300;
  auto within_half = [&](const Scenario& s) {
    std::vector<bool> in;
    MonteCarloOptions o;
    o.runs = n;
    o.seed = testing_seed(s.seed);
    o.threads = 2;
    o.on_result = [&](const EpisodeResult& r) { in.push_back(r.estimate_error_m <= 0.5 * r.success_radius_m); };
    run_monte_carlo(s, o);
    return in;
  };
  const auto fitted = within_half(office("true")), centroid = within_half(office("false"));
  int b = 0, c = 0, misses = 0;
  for (std::size_t k = 0; k < n; ++k) {
    b += fitted[k] && !centroid[k];
    c += !fitted[k] && centroid[k];
    misses += !fitted[k];
  }
  EXPECT_GT(b - c, 3.0 * std::sqrt(static_cast<double>(b + c))) << "fit only " << b << ", centroid only " << c;
  RecordProperty("misses", misses);  // the issue-6 target of 5 % is not met without the d0 oracle
}

// gains: calibrate without the oracle: the robot estimates its own noise as the sample s.d. of 30
// packets heard standing at its start. With Gaussian noise and no rounding (n - 1) s^2 / sigma^2 is
// chi-square with n - 1 degrees of freedom, so over K episodes the mean of s^2 is sigma^2 within
// 4 s.e. = 4 sigma^2 sqrt(2 / (n - 1)) / sqrt(K). The calibrated run must also work end to end.
TEST(TaxisExperiment, CalibrationEstimatesTheNoiseItself) {
  for (const double sigma : {2.0, 6.0}) {
    const auto s = room({{"taxis.gains", "calibrate"},
                         {"taxis.estimator", "central_difference"},
                         {"taxis.iterations", "2"},
                         {"radio.quantization_db", "0"},
                         {"radio.noise_sigma_db", std::to_string(sigma)}});
    const std::uint64_t k = 80;
    double sum_s2 = 0.0;
    MonteCarloOptions o;
    o.runs = k;
    o.seed = testing_seed(s.seed);
    o.threads = 2;
    o.on_result = [&](const EpisodeResult& r) {
      ASSERT_TRUE(std::isfinite(r.noise_sigma_db));
      sum_s2 += r.noise_sigma_db * r.noise_sigma_db;
    };
    run_monte_carlo(s, o);
    const double n = 30, se = sigma * sigma * std::sqrt(2.0 / (n - 1)) / std::sqrt(static_cast<double>(k));
    EXPECT_NEAR(sum_s2 / static_cast<double>(k), sigma * sigma, 4 * se) << "true sigma " << sigma << " dB";
  }
}

// End to end, gains: calibrate with the linear fit on the ground in multipath. Standing still the
// robot measures only its receiver's noise, but the fading, frozen in space (5.6 dB s.d. in dB),
// is what a sweep of 2h fits through; calibrating h on the receiver noise alone made success fall
// as that noise fell (0.795, 0.465, 0.34 at 6, 2, 0 dB, 200 episodes). The robot now also measures
// the scatter about the trend along its calibration sweeps and calibrates on the larger: success at
// 0 dB receiver noise must not fall below success at 6 dB by more than 3 binomial s.e.
TEST(TaxisExperiment, CalibratedLinearFitDoesNotDependOnTheReceiverNoise) {
  auto at = [](double sigma) {
    auto s = room({{"taxis.gains", "calibrate"},
                   {"taxis.estimator", "linear_fit"},
                   {"radio.noise_sigma_db", std::to_string(sigma)}});
    s.seed = testing_seed(s.seed);
    return run(s, kRuns);
  };
  const auto quiet = at(0.0), noisy = at(6.0);
  EXPECT_GT(quiet.success_rate() - noisy.success_rate(), -3 * experiment::success_rate_se_difference(quiet, noisy))
      << "success at 0 dB " << quiet.success_rate() << ", at 6 dB " << noisy.success_rate();
}

// Issue 26: where the robot cannot estimate the gradient at its start (no packet heard: the
// receiver's sensitivity is above every reading), the calibration assumes |g0| = 1 dB/m; the
// episode's record says so. One that hears its node does not.
TEST(TaxisExperiment, ACalibrationThatCannotEstimateTheGradientSaysSo) {
  const auto fallbacks = [](const Scenario& s) {
    MonteCarloOptions o;
    o.runs = 3;
    o.seed = s.seed;
    o.threads = 1;
    int n = 0;
    o.on_result = [&](const EpisodeResult& r) { n += r.gain_fallback ? 1 : 0; };
    run_monte_carlo(s, o);
    return n;
  };
  EXPECT_EQ(fallbacks(room({{"taxis.gains", "calibrate"}, {"taxis.iterations", "2"}, {"radio.sensitivity_dbm", "30"}})),
            3);
  EXPECT_EQ(fallbacks(room({{"taxis.gains", "calibrate"}, {"taxis.iterations", "2"}})), 0);
}

TEST(Quantiles, ExactMedianAndInfinity) {
  Quantiles q;
  for (double v : {3.0, 1.0, 2.0, std::numeric_limits<double>::infinity()}) q.add(v);
  EXPECT_DOUBLE_EQ(q.median(), 2.5);
  EXPECT_TRUE(std::isinf(q.quantile(1.0)));
}

}  // namespace
}  // namespace rftaxis::experiment
