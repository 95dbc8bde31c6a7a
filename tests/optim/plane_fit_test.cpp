// Plane fit (continuous taxis): the slope's covariance is sigma^2 (X'X)^-1 ~ sigma^2 / (N S^2).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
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

TEST(PlaneFit, RefusesDegenerateGeometry) {
  std::vector<PlaneSample> line;
  for (int j = 0; j < 20; ++j) line.push_back({Eigen::Vector2d(0.1 * j, 0.0), 1.0 * j});
  EXPECT_FALSE(fit_plane(line).has_value());  // no lateral excitation: g_y is not observable
  EXPECT_FALSE(fit_plane(std::span<const PlaneSample>(line.data(), 2)).has_value());
}

}  // namespace
}  // namespace rftaxis::optim
