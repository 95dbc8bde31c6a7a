// Spall's claim (1992, 1998): for p = 10 on the skewed quartic, at an equal number of loss
// measurements SPSA (2 per iteration) reaches a lower normalised loss L(t_n)/L(t_0) than
// FDSA (2p = 20 per iteration). Same gains for both: Spall 1998's practical exponents
// alpha = 0.602, gamma = 0.101, A = 10% of each method's iteration count, a = 0.2, and
// h = 0.2 (of the order of the noise sd sigma sqrt(p + 1) = 0.33 at t0, as Spall advises).
// a = 0.2 is inside the region where neither method runs away: with noise growing like |t|,
// a = 0.5, h = 0.1 sends some runs of both methods beyond L(t0). Over the grid
// a in {0.2, 0.5, 1}, h in {0.1, 0.2}, 2000 and 10000 measurements, SPSA had the lower mean in
// every cell (docs/optim.md); the test pins one cell. Means over runs with shared seeds.
#include "rftaxis/optim/run.hpp"
#include "rftaxis/optim/test_problems.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "rftaxis/experiment/statistics.hpp"

namespace rftaxis::optim {
namespace {

std::vector<double> normalised_losses(const Estimator& est, int measurements, int runs) {
  const SkewedQuartic q;  // p = 10, sigma = 0.1, t0 = ones
  const int per_iteration = name(est) == "spsa" ? 2 : 2 * q.p;
  SaOptions o;
  o.sense = Sense::kMinimize;
  o.iterations = measurements / per_iteration;
  o.gains = GainSchedule{0.2, 0.1 * o.iterations, 0.602, 0.2, 0.101};
  std::vector<double> out;
  for (int r = 0; r < runs; ++r) {
    Rng rng(derive_seed(1998, static_cast<std::uint64_t>(r)));
    const RunResult res = run(q, q.start(), o, est, rng);
    EXPECT_EQ(res.summary.packets_used, o.iterations * per_iteration);
    out.push_back(q.loss(res.x) / q.loss(q.start()));
  }
  return out;
}

TEST(SkewedQuartic, LossAtStartIsSpallsNormaliser) {
  const SkewedQuartic q;
  EXPECT_NEAR(q.loss(q.start()), 4.178, 5e-4);
  EXPECT_EQ(q.loss(Eigen::VectorXd::Zero(10)), 0.0);
  // Gradient against central differences of the noise-free loss.
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10, -0.5, 1.0);
  const Eigen::VectorXd g = q.gradient(t);
  for (int i = 0; i < 10; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(10);
    e(i) = 1e-5;
    EXPECT_NEAR(g(i), (q.loss(t + e) - q.loss(t - e)) / 2e-5, 1e-7);
  }
}

// The direction is asserted with the paired standard error of the difference of means.
TEST(SkewedQuartic, SpsaBeatsFdsaAtEqualMeasurements) {
  const int measurements = 2000, runs = 100;
  const auto spsa = normalised_losses(Spsa{1}, measurements, runs);
  const auto fdsa = normalised_losses(CentralDifference{1}, measurements, runs);
  std::vector<double> diff(runs);
  for (int r = 0; r < runs; ++r) diff[r] = fdsa[r] - spsa[r];
  const auto ms = experiment::sample_moments(spsa), mf = experiment::sample_moments(fdsa), md = experiment::sample_moments(diff);
  std::printf("[ quartic  ] %d measurements: SPSA L/L0 = %.4f (se %.4f), FDSA %.4f (se %.4f), "
              "ratio SPSA/FDSA %.3f\n",
              measurements, ms.mean, ms.se_mean, mf.mean, mf.se_mean, ms.mean / mf.mean);
  EXPECT_LT(ms.mean, mf.mean);
  EXPECT_GT(md.mean, 3.0 * md.se_mean);
}

}  // namespace
}  // namespace rftaxis::optim
