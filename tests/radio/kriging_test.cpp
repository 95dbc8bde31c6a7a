// Local simple kriging (radio/kriging.hpp) against exact Gaussian-process draws: exact at the
// samples without nugget, the prior far from them, and z-scores (truth - mean) / sd ~ N(0, 1) at
// held-out points, for the global predictor and for the local one (kriging on the k nearest sites
// is the exact posterior given those sites, so it too is calibrated, only less sharp).
#include "rftaxis/radio/kriging.hpp"
#include "rftaxis/radio/measured_field.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "../seek/testing_seed.hpp"

namespace rftaxis::radio {
namespace {

// Exact draw of the field at `sites` (distinct): L z with L L' = K.
std::vector<double> gp_draw(const std::vector<Vec3>& sites, const ExponentialCovariance& cov, Rng& rng) {
  const auto n = static_cast<Eigen::Index>(sites.size());
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      K(i, j) = K(j, i) = cov.covariance_db2((sites[static_cast<std::size_t>(i)] - sites[static_cast<std::size_t>(j)]).norm());
  K.diagonal().array() += 1e-10 * cov.sigma_db * cov.sigma_db;
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = rng.normal();
  const Eigen::VectorXd s = Eigen::LLT<Eigen::MatrixXd>(K).matrixL() * z;
  return {s.data(), s.data() + n};
}

std::vector<Vec3> random_sites(int n, double side, Rng& rng) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(rng.uniform(0, side), rng.uniform(0, side), 1.3);
  return p;
}

TEST(Kriging, ExactAtTheSamplesWithoutNuggetAndThePriorFarAway) {
  Rng rng(11);
  const ExponentialCovariance cov{4.0, 1.5, 0.0};
  const auto sites = random_sites(200, 10.0, rng);
  const auto values = gp_draw(sites, cov, rng);
  const LocalKriging k(sites, values, cov, {32, 0.0});
  EXPECT_EQ(k.sites(), 200u);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const auto p = k.predict(sites[i]);
    // The 1e-10 relative jitter on the diagonal leaves an error of order 1e-10 sigma^2 / sigma.
    EXPECT_NEAR(p.mean_db, values[i], 1e-6) << "site " << i;
    EXPECT_LT(p.sd_db, 1e-3) << "site " << i;
  }
  const auto far = k.predict(Vec3(100, 100, 1.3));  // beyond 5 d_c of every site
  EXPECT_EQ(far.sites, 0);
  EXPECT_EQ(far.mean_db, 0.0);
  EXPECT_EQ(far.sd_db, 4.0);
}

TEST(Kriging, RepeatedReadingsAtOneSiteAreTheirMean) {
  // Two readings y1, y2 at one site with nugget tau: the same posterior as one reading (y1 + y2) / 2
  // with noise tau^2 / 2.
  const ExponentialCovariance cov{3.0, 2.0, 2.0};
  const Vec3 a(0, 0, 0), b(1, 0, 0), x(0.4, 0.3, 0);
  const LocalKriging twice({a, a, b}, {1.0, 3.0, -1.0}, cov);
  const double s2 = 9.0, t2 = 4.0;
  Eigen::Matrix2d K;
  K << s2 + t2 / 2, cov.covariance_db2(1.0), cov.covariance_db2(1.0), s2 + t2;
  const Eigen::Vector2d c(cov.covariance_db2(x.norm()), cov.covariance_db2((x - b).norm()));
  const Eigen::Vector2d w = K.ldlt().solve(c);
  const auto p = twice.predict(x);
  EXPECT_NEAR(p.mean_db, w.dot(Eigen::Vector2d(2.0, -1.0)), 1e-9);
  EXPECT_NEAR(p.sd_db, std::sqrt(s2 - c.dot(w)), 1e-9);
  EXPECT_EQ(twice.sites(), 2u);
}

// z = (S(x) - mean) / sd over R independent worlds, one held-out point each: E z = 0 and Var z = 1
// exactly for an exact posterior. Tolerances: 4 standard errors, 1/sqrt(R) for the mean and
// sqrt(2/(R-1)) for the variance (Gaussian z).
void expect_calibrated(double nugget_db, int neighbours) {
  const int R = 600;
  const ExponentialCovariance cov{4.0, 1.0, nugget_db};
  double sum = 0, sum2 = 0, sum_g = 0, sum2_g = 0;
  for (int r = 0; r < R; ++r) {
    Rng rng(derive_seed(rftaxis::testing::testing_seed(2024), static_cast<std::uint64_t>(r)));
    auto sites = random_sites(121, 6.0, rng);
    const auto field = gp_draw(sites, cov, rng);
    const Vec3 test = sites.back();
    const double truth = field.back();
    sites.pop_back();
    std::vector<double> y(field.begin(), field.end() - 1);
    for (auto& v : y) v += nugget_db * rng.normal();
    const LocalKriging k(sites, y, cov, {neighbours, 0.0});
    const auto p = k.predict(test);
    const double z = (truth - p.mean_db) / p.sd_db;
    sum += z, sum2 += z * z;
    const auto g = k.predict_global({test}).front();
    const double zg = (truth - g.mean_db) / g.sd_db;
    sum_g += zg, sum2_g += zg * zg;
  }
  const double mean = sum / R, var = sum2 / R - mean * mean;
  const double mean_g = sum_g / R, var_g = sum2_g / R - mean_g * mean_g;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(R)) << "local, nugget " << nugget_db;
  EXPECT_NEAR(var, 1.0, 4.0 * std::sqrt(2.0 / (R - 1))) << "local, nugget " << nugget_db;
  EXPECT_NEAR(mean_g, 0.0, 4.0 / std::sqrt(R)) << "global, nugget " << nugget_db;
  EXPECT_NEAR(var_g, 1.0, 4.0 * std::sqrt(2.0 / (R - 1))) << "global, nugget " << nugget_db;
}

TEST(Kriging, ZScoresOfAGpDrawAreStandardNormalWithoutNugget) { expect_calibrated(0.0, 16); }
TEST(Kriging, ZScoresOfAGpDrawAreStandardNormalWithNugget) { expect_calibrated(3.0, 16); }

TEST(Kriging, LocalOverEverySiteIsTheGlobalPredictor) {
  Rng rng(5);
  const ExponentialCovariance cov{4.0, 1.5, 2.0};
  const auto sites = random_sites(300, 10.0, rng);
  auto y = gp_draw(sites, cov, rng);
  for (auto& v : y) v += 2.0 * rng.normal();
  const std::vector<Vec3> test = random_sites(20, 10.0, rng);
  const LocalKriging all(sites, y, cov, {300, 100.0});
  const auto global = all.predict_global(test);
  for (std::size_t i = 0; i < test.size(); ++i) {
    const auto p = all.predict(test[i]);
    EXPECT_NEAR(p.mean_db, global[i].mean_db, 1e-8);
    EXPECT_NEAR(p.sd_db, global[i].sd_db, 1e-8);
  }
}

// Issue 26: a kriging system that cannot be solved was not checked, and its NaN became the plain law
// silently (MeasuredField's grid). sigma = 1e160 dB is finite but sigma^2 overflows: every entry of
// the system is infinite and the factorisation's result NaN.
TEST(Kriging, AnUnsolvableSystemIsThePriorFlaggedNeverNaN) {
  const ExponentialCovariance cov{1e160, 1.0, 0.0};
  const std::vector<Vec3> sites = {Vec3(0, 0, 1), Vec3(0.5, 0, 1), Vec3(0, 0.5, 1)};
  const LocalKriging k(sites, {1.0, 2.0, 3.0}, cov, {8, 0.0});
  const auto p = k.predict(Vec3(0.2, 0.2, 1));
  EXPECT_TRUE(p.failed);
  EXPECT_EQ(p.mean_db, 0.0);
  EXPECT_EQ(p.sd_db, cov.sigma_db);
  EXPECT_EQ(p.sites, 0);
  EXPECT_THROW((void)k.predict_global({Vec3(0.2, 0.2, 1)}), Error);
  // The grid counts the points where it fell back to the law, so the load can say so.
  const MeasuredField field({-40.0, 2.0, 1.0, 0.1, Vec3(5, 5, 2), 1.0}, LocalKriging(sites, {1.0, 2.0, 3.0}, cov, {8, 0.0}),
                            FieldGrid{Vec2(0, 0), Vec2(1, 1), 0.5});
  EXPECT_EQ(field.grid_points(), 9u);
  EXPECT_GT(field.failed_points(), 0u);
  for (const double x : {0.0, 0.25, 0.5, 1.0}) EXPECT_FALSE(std::isnan(field.residual_db(Vec3(x, x, 0)))) << x;
  // A solvable one flags nothing.
  const LocalKriging ok(sites, {1.0, 2.0, 3.0}, {4.0, 1.0, 0.0}, {8, 0.0});
  EXPECT_FALSE(ok.predict(Vec3(0.2, 0.2, 1)).failed);
}

TEST(Kriging, RejectsBadInput) {
  EXPECT_THROW(LocalKriging({}, {}, {4, 1, 0}), Error);
  EXPECT_THROW(LocalKriging({Vec3::Zero()}, {1.0, 2.0}, {4, 1, 0}), Error);
  EXPECT_THROW(LocalKriging({Vec3::Zero()}, {1.0}, {4, 0, 0}), Error);
  EXPECT_THROW(LocalKriging({Vec3::Zero()}, {std::nan("")}, {4, 1, 0}), Error);
  EXPECT_THROW(LocalKriging({Vec3::Zero()}, {1.0}, {4, 1, 0}, {0, 0.0}), Error);
}

}  // namespace
}  // namespace rftaxis::radio
