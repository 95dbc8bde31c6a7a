// The calibration's building blocks: least squares, the semivariogram model fit, the sandwich,
// the block bootstrap, residual statistics, survey assembly and the radio block.
#include <gtest/gtest.h>

#include <cmath>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/correlated_fit.hpp"
#include "rftaxis/calibrate/radio_block.hpp"
#include "rftaxis/calibrate/residual_stats.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/calibration_run.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "synthetic_survey.hpp"

namespace rftaxis::calibrate {
namespace {

TEST(Ols, RecoversExactCoefficientsAndRefusesARankDeficientDesign) {
  Eigen::MatrixXd X(5, 2);
  X << 1, 0, 1, 1, 1, 2, 1, 3, 1, 4;
  const Eigen::VectorXd y = X * Eigen::Vector2d(-40.0, -2.5);
  const auto r = ols(X, y);
  EXPECT_NEAR(r.beta[0], -40.0, 1e-12);
  EXPECT_NEAR(r.beta[1], -2.5, 1e-12);
  EXPECT_NEAR(r.residuals.norm(), 0.0, 1e-10);
  EXPECT_NEAR((r.xtx_inverse * (X.transpose() * X) - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-12);
  Eigen::MatrixXd flat(5, 2);
  flat << 1, 2, 1, 2, 1, 2, 1, 2, 1, 2;
  EXPECT_THROW(ols(flat, y), Error);
}

TEST(Variogram, FitRecoversTheModelFromExactBins) {
  const ExponentialVariogram truth{9.0, 16.0, 1.3};
  std::vector<SemivariogramBin> bins;
  for (int k = 0; k < 25; ++k) {
    const double h = 0.1 + 0.2 * k;
    bins.push_back({h, truth.gamma_db2(h), static_cast<std::uint64_t>(1000 + 100 * k)});
  }
  const auto fit = fit_exponential(bins);
  EXPECT_TRUE(fit.converged) << fit.lm_status;
  EXPECT_NEAR(fit.model.nugget_db2, 9.0, 1e-6);
  EXPECT_NEAR(fit.model.partial_sill_db2, 16.0, 1e-6);
  EXPECT_NEAR(fit.model.range_m, 1.3, 1e-6);
  EXPECT_LT(fit.rms_relative_error, 1e-9);
  EXPECT_TRUE(fit.message.empty());
}

TEST(Variogram, EmpiricalSemivariogramOfKnownValues) {
  // Three points on a line, values 0, 1, 3: pairs (0,1) at 1 m -> 0.5, (1,2) at 1 m -> 2, (0,2) at 2 m -> 4.5.
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  Eigen::VectorXd v(3);
  v << 0, 1, 3;
  const auto bins = empirical_semivariogram(p, v, {0, 0, 0}, {0.5, 2.5});
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_DOUBLE_EQ(bins[0].lag_m, 1.0);
  EXPECT_DOUBLE_EQ(bins[0].gamma_db2, 0.5 * (0.5 + 2.0));
  EXPECT_EQ(bins[0].pairs, 2u);
  EXPECT_DOUBLE_EQ(bins[1].gamma_db2, 4.5);
  // Pairs across groups are not used.
  EXPECT_EQ(empirical_semivariogram(p, v, {0, 1, 1}, {0.5, 2.5}).size(), 1u);
}

TEST(Intervals, NormalQuantileMatchesReferenceValues) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167813, 1e-11);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-9);
  EXPECT_THROW(normal_quantile(1.0), Error);
}

TEST(Intervals, BinnedSandwichMatchesTheExactOne) {
  Rng rng(3);
  testing::PathSpec ps;
  ps.length_m = 60;
  ps.step_m = 0.2;
  const auto stops = testing::robot_path(ps, rng);
  const Survey s = testing::synthetic_survey(stops, {Vec3(3, 3, 2)}, {}, 2, rng);
  const auto pr = node_problem(s.nodes[0], {});
  CorrelatedFitOptions o;
  o.bootstrap_resamples = 0;
  const auto fit = CorrelatedRegression(pr, o).refit(pr.y);
  const Eigen::MatrixXd exact = model_covariance(pr, fit.ols, {fit.models[0]});
  // 1 cm distance bins: exp(-d/a) varies by < 0.5 % across a bin for a >= 1 m; the bin mean's error is second order.
  EXPECT_LT((fit.covariance - exact).norm() / exact.norm(), 1e-3);
  EXPECT_EQ(fit.intervals[1].lo, fit.normal[1].lo);
}

TEST(Intervals, BlockBootstrapOfIndependentReadingsMatchesOls) {
  // Independent residuals (no shadowing): any block length gives the OLS standard errors. Tolerance:
  // the Monte Carlo error of a bootstrap sd from B = 2000 (sqrt(1/(2B)) = 1.6 %) plus the bootstrap's
  // own error from a few hundred blocks (~sqrt(2/blocks) ~ 8 %): 15 %.
  Rng rng(8);
  testing::PathSpec ps;
  ps.length_m = 200;
  ps.step_m = 0.25;
  testing::Truth t;
  t.sigma_db = 1e-6;
  const auto stops = testing::robot_path(ps, rng);
  const Survey s = testing::synthetic_survey(stops, {Vec3(3, 3, 2)}, t, 1, rng);
  const auto pr = node_problem(s.nodes[0], {});
  const auto fit = ols(pr.X, pr.y);
  BootstrapOptions bo;
  bo.block_m = 0.5;
  bo.resamples = 2000;
  const auto b = block_bootstrap(pr, bo, rng);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(b.sd[k] / std::sqrt(fit.iid_covariance(k, k)), 1.0, 0.15) << k;
  bo.method = IntervalMethod::kTiles;
  bo.block_m = 0.5;
  const auto tiles = block_bootstrap(pr, bo, rng);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(tiles.sd[k] / std::sqrt(fit.iid_covariance(k, k)), 1.0, 0.15) << k;
}

TEST(ResidualStats, GaussianAndSkewedSamples) {
  Rng rng(99);
  std::vector<double> g, e;
  const int n = 20000;
  for (int i = 0; i < n; ++i) g.push_back(3.0 + 2.0 * rng.normal()), e.push_back(-std::log(1.0 - rng.uniform()));
  const auto sg = residual_stats(g);
  // Standard errors under normality: skewness sqrt(6/n), excess kurtosis sqrt(24/n); 4 of them.
  EXPECT_NEAR(sg.mean_db, 3.0, 4 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(sg.sd_db, 2.0, 4 * 2.0 / std::sqrt(2.0 * n));
  EXPECT_NEAR(sg.skewness, 0.0, 4 * std::sqrt(6.0 / n));
  EXPECT_NEAR(sg.excess_kurtosis, 0.0, 4 * std::sqrt(24.0 / n));
  EXPECT_LT(sg.anderson_darling, 1.035);  // the 1 % critical value of A*^2 (Stephens 1974)
  EXPECT_LT(sg.jarque_bera, 9.21);        // chi^2_2, 1 %
  EXPECT_NEAR(sg.mad_sd_db, 2.0, 0.1);
  const auto se = residual_stats(e);  // Exp(1): skewness 2, excess kurtosis 6
  EXPECT_NEAR(se.skewness, 2.0, 0.3);
  EXPECT_GT(se.anderson_darling, 100.0);
  EXPECT_THROW(residual_stats({1, 2, 3}), Error);
}

TEST(Survey, StopsPathAndTimeOrder) {
  std::vector<RawReading> rows = {{Vec3(0, 0, 1), 0, -50, 2.0, 3},
                                  {Vec3(0, 0, 1), 1, -60, 0.0, 1},
                                  {Vec3(0, 0, 1), 0, -51, 0.0, 2},
                                  {Vec3(3, 4, 1), 0, -55, 5.0, 4}};
  const Survey s = make_survey(rows, true, {"a", "b"}, {Vec3(0, 0, 2), Vec3(1, 1, 2)}, "x.csv");
  EXPECT_EQ(s.stops, 3u);  // time 0 (two nodes), time 2 (same place), time 5
  EXPECT_DOUBLE_EQ(s.path_length_m, 5.0);
  ASSERT_EQ(s.nodes[0].readings.size(), 3u);
  EXPECT_EQ(s.nodes[0].readings[0].line, 2);  // time order
  EXPECT_EQ(s.nodes[0].readings[1].stop, 1u);
  EXPECT_DOUBLE_EQ(s.nodes[0].readings[2].path_m, 5.0);
  EXPECT_EQ(s.readings(), 4u);
}

std::string survey_error(const std::string& csv, const std::vector<io::NodePosition>& nodes, std::size_t min) {
  try {
    make_survey(io::parse_survey_csv(csv, "s.csv"), nodes, "n.csv", min);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Survey, NodesWithoutPositionsOrReadingsAreErrors) {
  const std::string csv = "x_m,y_m,node,rssi_dbm\n0,0,a,-50\n1,0,a,-51\n2,0,b,-60\n";
  EXPECT_EQ(survey_error(csv, {{"a", Vec3::Zero(), 2}}, 1),
            "s.csv:4: node: node 'b' has no position (give --node b=X,Y[,Z], a --nodes CSV or a scenario that names it)");
  EXPECT_EQ(survey_error(csv, {{"a", Vec3::Zero(), 2}, {"b", Vec3::Zero(), 3}, {"c", Vec3::Zero(), 4}}, 1),
            "n.csv:4: node: node 'c' has no readings in s.csv");
  EXPECT_EQ(survey_error(csv, {{"a", Vec3::Zero(), 2}, {"b", Vec3::Zero(), 3}}, 2),
            "s.csv:4: node: node 'b' has 1 readings, fewer than the minimum 2");
  EXPECT_EQ(survey_error(csv, {{"a", Vec3::Zero(), 2}, {"b", Vec3::Zero(), 3}}, 1), "no error");
}

TEST(RadioBlock, IsAScenarioThatLoadsAndCarriesThePooledFit) {
  Rng rng(12);
  testing::PathSpec ps;
  ps.length_m = 80;
  ps.step_m = 0.2;
  const auto stops = testing::robot_path(ps, rng);
  const Survey s = testing::synthetic_survey(stops, {Vec3(3, 3, 2), Vec3(7, 5, 2.2)}, {}, 1, rng);
  CalibrationOptions o;
  o.bootstrap_resamples = 50;
  o.block_resamples = 50;
  const Calibration c = calibrate(s, o);
  RadioBlockOptions rb;
  rb.mean_height_m = 0.8;
  const auto yaml = radio_block_yaml(c, rb);
  const auto scenario = experiment::parse_scenario("world: {bounds: {min: [0, 0], max: [9, 7]}}\n" + yaml, "<radio block>");
  const auto& law = std::get<radio::LogDistancePathLoss>(scenario.channel.path_loss);
  EXPECT_NEAR(law.exponent, c.pooled.exponent.value, 1e-4);
  EXPECT_EQ(law.near_field, radio::LogDistancePathLoss::NearField::kContinued);
  EXPECT_NEAR(law.min_distance_m, 0.8, 1e-9);
  ASSERT_EQ(scenario.channel.nodes.size(), 2u);
  // tx_power - L0 = P0 (to the 3 decimals written)
  EXPECT_NEAR(scenario.channel.nodes[1].tx_power_dbm - law.reference_loss_db, c.pooled.p0_dbm[1].value, 2e-3);
  ASSERT_TRUE(scenario.channel.shadowing.has_value());
  EXPECT_NEAR(scenario.channel.shadowing->sigma_db, c.pooled.pooled.model.sigma_db(), 1e-3);
  EXPECT_NEAR(scenario.measurement.noise_sigma_db, c.pooled.pooled.model.nugget_sd_db(), 1e-3);
}

// Issue 26: the bootstrap switches to approximate spectral draws above max_cholesky_sites sites and
// leaves out replicates it cannot refit, and calibration.json said neither.
TEST(Bootstrap, SaysHowItDrewAndHowManyReplicatesItKept) {
  Rng rng(12);
  testing::PathSpec ps;
  ps.length_m = 60;
  ps.step_m = 0.2;
  const auto stops = testing::robot_path(ps, rng);
  const Survey s = testing::synthetic_survey(stops, {Vec3(3, 3, 2)}, {}, 1, rng);
  CorrelatedFitOptions o;
  o.semivariogram = {0.2, 0.0};
  o.bootstrap_resamples = 50;
  const auto exact = CorrelatedRegression(node_problem(s.nodes[0], {}), o).fit(7);
  EXPECT_EQ(exact.bootstrap_draws, (std::vector<std::string>{"cholesky"}));
  EXPECT_EQ(exact.bootstrap_resamples, 50);
  EXPECT_GE(exact.bootstrap_used, 25);
  EXPECT_LE(exact.bootstrap_used, 50);
  o.max_cholesky_sites = 10;  // fewer than the survey's sites
  const auto spectral = CorrelatedRegression(node_problem(s.nodes[0], {}), o).fit(7);
  EXPECT_EQ(spectral.bootstrap_draws, (std::vector<std::string>{"spectral"}));
  // calibration.json carries it, per node and pooled.
  CalibrationOptions co;
  co.bootstrap_resamples = 50;
  co.block_resamples = 50;
  const auto j = experiment::calibration_json(calibrate(s, co));
  const auto& b = j.at("nodes").at(0).at("bootstrap");
  EXPECT_EQ(b.at("method"), "cholesky");
  EXPECT_EQ(b.at("replicates"), 50);
  EXPECT_EQ(b.at("kept").get<int>() + b.at("left_out").get<int>(), 50);
  EXPECT_EQ(j.at("pooled").at("bootstrap").at("method"), "cholesky");
}

}  // namespace
}  // namespace rftaxis::calibrate
