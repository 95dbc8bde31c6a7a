// Plane fit (continuous taxis): the slope's covariance is sigma^2 (X'X)^-1 ~ sigma^2 / (N S^2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::optim {
namespace {

struct Moments {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
};

// R repetitions of N samples on a fixed design (uniform in an L x L square: S^2 = L^2/12 per axis)
// of f = 3 + g.x with i.i.d. N(0, sigma^2) noise.
Moments repeat_fit(const PlaneFitOptions& options, int reps, const std::vector<Eigen::VectorXd>& design,
                   const Eigen::Vector2d& g, double sigma, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector2d> fits;
  std::vector<PlaneSample> samples(design.size());
  for (int r = 0; r < reps; ++r) {
    for (std::size_t j = 0; j < design.size(); ++j)
      samples[j] = {design[j], 3.0 + g.dot(design[j]) + sigma * rng.normal()};
    const auto fit = fit_plane(samples, options);
    if (!fit.has_value()) {  // ASSERT_* cannot return a value: fail and stop here instead
      ADD_FAILURE() << "fit_plane gave no fit on repetition " << r;
      return {};
    }
    fits.push_back(fit->gradient);
  }
  Moments m;
  for (const auto& f : fits) m.mean += f;
  m.mean /= reps;
  for (const auto& f : fits) m.cov += (f - m.mean) * (f - m.mean).transpose();
  m.cov /= reps - 1;
  return m;
}

TEST(PlaneFit, SlopeVarianceIsSigmaSquaredOverNSpreadSquared) {
  Rng rng(1);
  const int n = 60;
  const double side = 2.0, sigma = 2.0;
  std::vector<Eigen::VectorXd> design;
  for (int j = 0; j < n; ++j) design.push_back(Eigen::Vector2d(rng.uniform(0, side), rng.uniform(0, side)));
  Eigen::MatrixXd x(n, 2);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int j = 0; j < n; ++j) mean += design[j];
  mean /= n;
  for (int j = 0; j < n; ++j) x.row(j) = (design[j] - mean).transpose();
  const Eigen::Matrix2d theory = sigma * sigma * (x.transpose() * x).inverse();
  const int reps = 4000;
  PlaneFitOptions ls;
  ls.robust_iterations = 0;
  const auto m = repeat_fit(ls, reps, design, Eigen::Vector2d(1.5, -0.5), sigma, 2);
  // Unbiased (5 s.e.) and the variance within 5 s.e. of a sample variance, var sqrt(2/(R-1)).
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(m.mean[i], i == 0 ? 1.5 : -0.5, 5 * std::sqrt(theory(i, i) / reps));
    EXPECT_NEAR(m.cov(i, i), theory(i, i), 5 * theory(i, i) * std::sqrt(2.0 / (reps - 1)));
  }
  // The rule of thumb sigma^2 / (N S^2), S^2 = L^2 / 12: within 30 % for this random design.
  const double rule = sigma * sigma / (n * side * side / 12.0);
  EXPECT_NEAR(theory(0, 0), rule, 0.3 * rule);
  // Huber IRLS on Gaussian noise: about 95 % efficient (Huber 1964), so at most ~1/0.95 the LS
  // variance; allow 5 s.e. on top.
  const auto robust = repeat_fit(PlaneFitOptions{}, reps, design, Eigen::Vector2d(1.5, -0.5), sigma, 3);
  for (int i = 0; i < 2; ++i)
    EXPECT_LT(robust.cov(i, i), theory(i, i) / 0.95 * (1 + 5 * std::sqrt(2.0 / (reps - 1))));
}

// Deep outliers (fading nulls): Huber weights keep the slope, ordinary LS is dragged.
TEST(PlaneFit, RobustToOutliers) {
  Rng rng(4);
  std::vector<PlaneSample> samples;
  for (int j = 0; j < 200; ++j) {
    const Eigen::Vector2d x(rng.uniform(0, 3), rng.uniform(-0.3, 0.3));
    double y = 2.0 * x.x() + 0.5 * rng.normal();
    if (j % 10 == 0 && x.x() > 2.0) y -= 30.0;  // nulls at the far end
    samples.push_back({x, y});
  }
  PlaneFitOptions ls;
  ls.robust_iterations = 0;
  const double plain = fit_plane(samples, ls)->gradient.x();
  const double robust = fit_plane(samples)->gradient.x();
  EXPECT_LT(std::abs(robust - 2.0), 0.5 * std::abs(plain - 2.0));
}

// Stopping the IRLS passes once a reweighting after the first moves the gradient by less than t of
// its standard errors (step_tolerance_se) gives up the rest of a geometric approach to the fixed
// point: Huber IRLS contracts by rho ~ 0.25 per pass here, so the one skipped pass would have moved
// the gradient by about rho t. Windows like the controller's: a weaving 3 m path, 270 readings of a
// log-distance field with Rayleigh fading in dB (10 log10 of an Exp(1) power: the long lower tail
// the Huber weights act on) and 2 dB noise. Asserted over 400 windows at t = 0.1: the stopped
// gradient lies on average within t / 2 of the three-pass one (in the latter's covariance: rho
// below 1/2), its squared error about the true gradient is no larger on average than 1 % above the
// three-pass one's plus 3 standard errors of the paired difference, and a quarter of the fits at
// least do stop early (else the option did nothing). Stopping after the first reweighting instead
// (the scale not yet settled) lies 0.08 away on average and fails.
TEST(PlaneFit, StoppingAtAToleranceStaysCloseToTheFullPasses) {
  Rng rng(29);
  PlaneFitOptions stopped;
  stopped.step_tolerance_se = 0.1;
  const Eigen::Vector2d node(25.0, 15.0);
  std::vector<double> distance, excess;
  int differ = 0;
  for (int w = 0; w < 400; ++w) {
    const double heading = rng.uniform(0.0, 6.283);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading)), lateral(-along.y(), along.x());
    const Eigen::Vector2d start(rng.uniform(-10, 10), rng.uniform(-10, 10));
    std::vector<PlaneSample> samples;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int j = 0; j < 270; ++j) {
      const double s = 3.0 * j / 270.0;
      const Eigen::Vector2d x = start + s * along + 0.25 * std::sin(2.0 * 3.14159265 * s / 1.5) * lateral;
      const double fading_db = 10.0 * std::log10(-std::log(1.0 - rng.uniform()));
      samples.push_back({x, -40.0 - 30.0 * std::log10((x - node).norm()) + fading_db + 2.0 * rng.normal()});
      centroid += x / 270.0;
    }
    const Eigen::Vector2d truth = -30.0 / std::log(10.0) * (centroid - node) / (centroid - node).squaredNorm();
    const auto full = fit_plane(samples);
    const auto early = fit_plane(samples, stopped);
    ASSERT_TRUE(full && early);
    const Eigen::Matrix2d info = full->covariance.inverse();
    const Eigen::Vector2d dg = early->gradient - full->gradient, ef = full->gradient - truth,
                          ee = early->gradient - truth;
    distance.push_back(std::sqrt(dg.dot(info * dg)));
    excess.push_back(ee.dot(info * ee) - 1.01 * ef.dot(info * ef));
    differ += dg.norm() > 0.0;
  }
  const auto n = static_cast<double>(excess.size());
  double mean_distance = 0.0, mean = 0.0, ss = 0.0;
  for (std::size_t i = 0; i < excess.size(); ++i) mean_distance += distance[i] / n, mean += excess[i] / n;
  for (const double e : excess) ss += (e - mean) * (e - mean);
  const double se = std::sqrt(ss / (n - 1) / n);
  std::printf("%d of %.0f fits stopped early; mean distance to the three-pass fit %.4f s.e.; excess %.4f (s.e. %.4f)\n",
              differ, n, mean_distance, mean, se);
  EXPECT_GT(differ, static_cast<int>(n) / 4);
  EXPECT_LT(mean_distance, stopped.step_tolerance_se / 2);
  EXPECT_LT(mean, 3.0 * se);
}

TEST(PlaneFit, RefusesDegenerateGeometry) {
  std::vector<PlaneSample> line;
  for (int j = 0; j < 20; ++j) line.push_back({Eigen::Vector2d(0.1 * j, 0.0), 1.0 * j});
  EXPECT_FALSE(fit_plane(line).has_value());  // no lateral excitation: g_y is not observable
  EXPECT_FALSE(fit_plane(std::span<const PlaneSample>(line.data(), 2)).has_value());
}

}  // namespace
}  // namespace rftaxis::optim
