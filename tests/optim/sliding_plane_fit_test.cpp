// The sliding-window plane fit (issue 16) against the exact refit fit_plane on the same samples:
// equal up to rounding, along a long weaving path far from the origin, with a shrinking window and
// fading nulls that the Huber weights act on, in 2D and 3D.
//
// The tolerance is the first-order rounding bound of one weighted least-squares solve. The running
// sums (about an anchor at most two window lengths L from every sample; at most 3n additions since
// the last exact resum) and fit_plane's own sums carry absolute errors of at most
//   dN <= 4 n eps sum_j |z_j|^2,  db <= 4 n eps sum_j |y_j| |z_j|,  z_j = (1, x_j - anchor),
// so the solution beta = (c, g) moves by at most |dbeta| <= (dN |beta| + db) / lambda_min(N)
// (N = sum z z' of the centred design). The three IRLS passes carry a perturbation of beta through
// the residuals into the Huber weights; near the solution each pass is a contraction (the iteration
// converges), so they do not enlarge it. A wrong term in the incremental sums (a sign, a missing
// centring, stale weights) moves beta by O(|beta| / n) or more, far above the bound (~1e-7 here).
#include "rftaxis/optim/sliding_plane_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::optim {
namespace {

struct Worst {
  double ratio = 0.0;  // largest |difference| / bound
  int compared = 0, both_refused = 0;
};

// A robot's path: heading turning at random, a lateral weave (a helix in 3D) of 0.2 m over 6 m,
// 30 samples per second at 0.5 m/s, starting 30 m from the origin; values of a log-distance node
// 40 m away with 2 dB noise and, one sample in ten, a fading null 5-25 dB deep.
Worst slide(int p, std::uint64_t seed, const PlaneFitOptions& options = {}) {
  Rng rng(seed);
  SlidingPlaneFit sliding(p, options);
  std::deque<PlaneSample> window;
  std::deque<double> window_path;
  Eigen::VectorXd centre = Eigen::VectorXd::Constant(p, 30.0), node = Eigen::VectorXd::Constant(p, 60.0);
  double heading = rng.uniform() * 6.283, path = 0.0;
  const double ds = 0.5 / 30.0;
  Worst worst;
  const double eps = std::numeric_limits<double>::epsilon();
  for (int step = 0; step < 6000; ++step) {
    heading += 0.02 * rng.normal();
    Eigen::VectorXd along = Eigen::VectorXd::Zero(p), lateral = Eigen::VectorXd::Zero(p);
    along[0] = std::cos(heading), along[1] = std::sin(heading);
    lateral[0] = -std::sin(heading), lateral[1] = std::cos(heading);
    centre += ds * along;
    path += ds;
    const double phase = 2.0 * 3.14159265358979 * path / 6.0;
    Eigen::VectorXd x = centre + 0.2 * std::sin(phase) * lateral;
    if (p == 3) x[2] += 0.2 * std::cos(phase);
    double y = -20.0 - 30.0 * std::log10((x - node).norm()) + 2.0 * rng.normal();
    if (rng.uniform() < 0.1) y -= 5.0 + 20.0 * rng.uniform();
    window.push_back({x, y});
    window_path.push_back(path);
    sliding.push_back(x, y);
    // The window: 6 m, shrinking to 0.75 m over the second half (as the controller's does).
    const double length = step < 3000 ? 6.0 : std::max(0.75, 6.0 - (step - 3000) * 0.003);
    while (window_path.front() < path - length) window.pop_front(), window_path.pop_front(), sliding.pop_front();
    if (sliding.size() != window.size()) {
      ADD_FAILURE() << "window sizes differ at step " << step;
      return worst;
    }
    if (step % 7 != 0) continue;
    const std::vector<PlaneSample> samples(window.begin(), window.end());
    const auto exact = fit_plane(samples, options);
    const auto fast = sliding.fit();
    EXPECT_EQ(exact.has_value(), fast.has_value()) << "step " << step;
    if (!exact || !fast) {
      worst.both_refused += !exact && !fast;
      continue;
    }
    // The bound (see the top of the file), from the samples about the worst-placed anchor.
    const auto n = static_cast<double>(samples.size());
    double zz = 0.0, yz = 0.0;
    Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p + 1, p + 1);
    for (const auto& s : samples) {
      Eigen::VectorXd z(p + 1);
      z[0] = 1.0;
      z.tail(p) = s.position - exact->centroid;
      normal += z * z.transpose();
      const double far = z.tail(p).norm() + 2.0 * length;
      zz += 1.0 + far * far;
      yz += std::abs(s.value) * (1.0 + far);
    }
    const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(normal).eigenvalues().minCoeff();
    Eigen::VectorXd beta(p + 1);
    beta << exact->intercept, exact->gradient;
    const double bound = 4.0 * n * eps * (zz * beta.norm() + yz) / lambda_min;
    Eigen::VectorXd fast_beta(p + 1);
    fast_beta << fast->intercept, fast->gradient;
    const double error = (fast_beta - beta).norm();
    EXPECT_LE(error, bound) << "step " << step << ", n = " << n;
    worst.ratio = std::max(worst.ratio, error / bound);
    // The rest follows from beta: the scale (a median of residuals) and the covariance.
    EXPECT_NEAR(fast->residual_scale, exact->residual_scale, 1e-9 * exact->residual_scale);
    EXPECT_LE((fast->covariance - exact->covariance).norm(), 1e-8 * exact->covariance.norm());
    EXPECT_NEAR(fast->min_spread2, exact->min_spread2, 1e-8 * exact->min_spread2 + 1e-14);
    EXPECT_LE((fast->centroid - exact->centroid).norm(), 1e-12 * exact->centroid.norm());
    EXPECT_EQ(fast->samples, exact->samples);
    ++worst.compared;
  }
  return worst;
}

TEST(SlidingPlaneFit, EqualsTheExactRefitUpToRounding2D) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Worst w = slide(2, seed);
    EXPECT_GT(w.compared, 500);
    EXPECT_GT(w.both_refused, 0);  // the short late windows span too little of a weave
    RecordProperty("worst_ratio_seed_" + std::to_string(seed), std::to_string(w.ratio));
    std::printf("2D seed %llu: %d fits compared, worst |dbeta| / bound = %.3g\n", static_cast<unsigned long long>(seed),
                w.compared, w.ratio);
  }
}

TEST(SlidingPlaneFit, EqualsTheExactRefitUpToRounding3D) {
  for (std::uint64_t seed : {4u, 5u}) {
    const Worst w = slide(3, seed);
    EXPECT_GT(w.compared, 500);
    EXPECT_GT(w.both_refused, 0);  // the short late windows span too little of a weave
    std::printf("3D seed %llu: %d fits compared, worst |dbeta| / bound = %.3g\n", static_cast<unsigned long long>(seed),
                w.compared, w.ratio);
  }
}

// The median of |residual| when many residuals tie (integer dBm readings do): samples in mirrored
// pairs x, -x with the same value, the values +m and -m in equal numbers, so the least-squares
// plane is 0 up to rounding and stays 0 through the Huber passes (the weights are mirror-symmetric),
// and |r_j| = m_j. With `ones`, `twos` and `threes` pairs of m = 1, 2 and 3 (per sign) the median
// is 2, tied with up to 4 `twos` - 1 others: the exact value 1.4826 * 2 whichever way the fit
// selects it (the first fit has no guess; the second's guess band holds the tied block, counted
// element by element when it is small, by introselect when not). A selection of the wrong rank or
// of a stale residual gives 1 or 3.
double tied_scale(std::size_t ones, std::size_t twos, std::size_t threes, bool second_fit) {
  Rng rng(17);
  SlidingPlaneFit f(2);
  std::vector<PlaneSample> samples;
  for (const auto& [count, m] : {std::pair{ones, 1.0}, std::pair{twos, 2.0}, std::pair{threes, 3.0}}) {
    for (std::size_t k = 0; k < 2 * count; ++k) {
      const double angle = (rng.uniform() - 0.5) * 3.0, rho = 0.5 + rng.uniform();
      Eigen::VectorXd x(2);
      x << 10.0 + rho * std::cos(angle), 20.0 + rho * std::sin(angle);
      const double v = -60.0 + (k % 2 == 0 ? m : -m);
      samples.push_back({x, v});
      samples.push_back({Eigen::Vector2d(20.0, 40.0) - x, v});
    }
  }
  for (const auto& s : samples) f.push_back(s.position, s.value);
  const auto exact = fit_plane(samples);
  EXPECT_TRUE(exact.has_value());
  if (!exact) return 0.0;
  EXPECT_NEAR(exact->residual_scale, 1.4826 * 2.0, 1e-9);
  auto fast = f.fit();
  if (second_fit && fast) fast = f.fit();
  EXPECT_TRUE(fast.has_value());
  return fast ? fast->residual_scale : 0.0;
}

TEST(SlidingPlaneFit, SelectsTheMedianAmongTiedResiduals) {
  for (const bool second : {false, true}) {
    EXPECT_NEAR(tied_scale(45, 10, 45, second), 1.4826 * 2.0, 1e-9) << "a small tied block, fit " << 1 + second;
    EXPECT_NEAR(tied_scale(20, 60, 20, second), 1.4826 * 2.0, 1e-9) << "a large tied block, fit " << 1 + second;
    EXPECT_NEAR(tied_scale(49, 2, 49, second), 1.4826 * 2.0, 1e-9) << "two pairs of twos, fit " << 1 + second;
  }
}

// A deferred scale is the same computation done later: bit for bit the fit of fit_into(out), along
// a sliding window where the median guesses of the passes matter; a window changed in between is
// refused, and nothing deferred leaves the fit as it is.
TEST(SlidingPlaneFit, DeferredScaleIsTheImmediateOneBitForBit) {
  Rng rng(23);
  SlidingPlaneFit now(2), later(2);
  PlaneFit a, b;
  int compared = 0;
  for (int j = 0; j < 3000; ++j) {
    const double s = 0.01 * j;
    Eigen::VectorXd x(2);
    x << s, 0.3 * std::sin(s);
    const double y = -50.0 + 2.0 * s + 3.0 * rng.normal() - (rng.uniform() < 0.1 ? 15.0 : 0.0);
    now.push_back(x, y), later.push_back(x, y);
    if (now.size() > 200) now.pop_front(), later.pop_front();
    if (j % 3 != 0) continue;
    const bool fitted = now.fit_into(a);
    ASSERT_EQ(later.fit_into(b, SlidingPlaneFit::Scale::kDeferred), fitted);
    if (!fitted) continue;
    EXPECT_TRUE(std::isnan(b.residual_scale));
    EXPECT_EQ(b.gradient, a.gradient);
    EXPECT_EQ(b.intercept, a.intercept);
    if (j % 2 == 0) {  // every other fit completed: the last pass's guess is then stale, as in use
      later.complete_scale(b);
      EXPECT_EQ(b.residual_scale, a.residual_scale) << j;
      EXPECT_EQ(b.covariance, a.covariance) << j;
      later.complete_scale(b);  // nothing left to do
      EXPECT_EQ(b.residual_scale, a.residual_scale);
      ++compared;
    }
  }
  EXPECT_GT(compared, 400);
  ASSERT_TRUE(later.fit_into(b, SlidingPlaneFit::Scale::kDeferred));
  Eigen::VectorXd x(2);
  x << 0.0, 1.0;
  later.push_back(x, -60.0);
  EXPECT_THROW(later.complete_scale(b), std::logic_error);
}

// Stopped at a step tolerance (the controller's default) the two stop at the same pass, so they
// still agree up to rounding (a step within rounding of the tolerance could split them: never
// seen, and about 1e-9 likely per fit).
TEST(SlidingPlaneFit, EqualsTheExactRefitUpToRoundingWhenStoppedEarly) {
  PlaneFitOptions stopped;
  stopped.step_tolerance_se = 0.1;
  for (const auto& [p, seed] : {std::pair{2, 6u}, std::pair{3, 7u}}) {
    const Worst w = slide(p, seed, stopped);
    EXPECT_GT(w.compared, 500);
    std::printf("%dD seed %u, stopped at 0.1 s.e.: %d fits compared, worst |dbeta| / bound = %.3g\n", p, seed,
                w.compared, w.ratio);
  }
}

TEST(SlidingPlaneFit, RefusesWhatFitPlaneRefuses) {
  SlidingPlaneFit f(2);
  EXPECT_FALSE(f.fit().has_value());  // empty
  Eigen::VectorXd x(2);
  for (int j = 0; j < 50; ++j) {  // a straight line: no lateral spread
    x << 0.01 * j, 0.0;
    f.push_back(x, static_cast<double>(j));
  }
  EXPECT_FALSE(f.fit().has_value());
  f.clear();
  EXPECT_EQ(f.size(), 0u);
  for (int j = 0; j < 3; ++j) {  // p + 1 samples: too few
    x << j, j * j;
    f.push_back(x, 1.0);
  }
  EXPECT_FALSE(f.fit().has_value());
  x << 5.0, -1.0;
  f.push_back(x, 1.0);
  EXPECT_TRUE(f.fit().has_value());
  for (int j = 0; j < 4; ++j) f.pop_front();
  EXPECT_TRUE(f.empty());
  EXPECT_FALSE(f.fit().has_value());
}

}  // namespace
}  // namespace rftaxis::optim
