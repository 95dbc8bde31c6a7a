// The tracked window fit (SlidingPlaneFit::track_into, issue 16; opt-in as
// taxis.continuous.tracked_fit): one Huber IRLS pass per control step from the last step's plane,
// instead of three from least squares (fit_plane, the reference). What is asserted here is the
// estimator; in closed loop it costs a little success (docs/performance.md).
//  - On a window that stands still, tracking is the IRLS iteration itself: once both have
//    converged (successive iterates equal to 1e-12) they sit at the same fixed point of Huber's
//    equations with the MAD scale, so tracked and fully iterated fits agree up to rounding.
//  - Sliding along a robot's weaving path through a plane with Gaussian noise and deep fading
//    nulls (the outliers the weights exist for), the tracked gradient at the end of each of 300
//    non-overlapping windows is compared with the reference fit of the same samples, against the
//    true gradient. A one-step M-estimator from a root-n consistent start is asymptotically the
//    M-estimator itself (Bickel 1975), so the tracked fit must be (a) unbiased: its mean error
//    within 3.5 standard errors of zero per axis, and (b) as accurate: its mean squared error at
//    most 5 % above the reference's (the non-inferiority margin: the price of Huber's own 95 %
//    efficiency) plus 3 standard errors of the paired difference. Least squares, which ignores the
//    nulls, loses about half its efficiency here and fails (b).
//  - The first tracked fit, and the first after more than half the window turned over, is the
//    reference fit, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

#include "../seek/testing_seed.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/plane_fit.hpp"
#include "rftaxis/optim/sliding_plane_fit.hpp"

namespace rftaxis::optim {
namespace {

using rftaxis::testing::testing_seed;

// A robot's path at 0.5 m/s, 30 samples/s: heading turning at random, a 0.2 m weave over 1.5 m (a
// helix in 3D), through the plane y = -60 + g . x with 2 dB Gaussian noise and, one sample in
// ten, a null 5-25 dB deep.
class Walk {
 public:
  Walk(int p, std::uint64_t seed) : p_(p), rng_(seed), at_(Eigen::VectorXd::Constant(p, 10.0)), gradient_(p) {
    gradient_ << 1.5, -0.8;
    if (p == 3) gradient_.conservativeResize(3), gradient_[2] = 0.6;
    heading_ = 6.283 * rng_.uniform();
  }
  const Eigen::VectorXd& gradient() const { return gradient_; }
  PlaneSample next() {
    const double ds = 0.5 / 30.0;
    heading_ += 0.02 * rng_.normal();
    Eigen::VectorXd along = Eigen::VectorXd::Zero(p_), lateral = Eigen::VectorXd::Zero(p_);
    along[0] = std::cos(heading_), along[1] = std::sin(heading_);
    lateral[0] = -std::sin(heading_), lateral[1] = std::cos(heading_);
    at_ += ds * along;
    path_ += ds;
    const double phase = 2.0 * 3.14159265358979 * path_ / 1.5;
    Eigen::VectorXd x = at_ + 0.2 * std::sin(phase) * lateral;
    if (p_ == 3) x[2] += 0.2 * std::cos(phase);
    double y = -60.0 + gradient_.dot(x) + 2.0 * rng_.normal();
    if (rng_.uniform() < 0.1) y -= 5.0 + 20.0 * rng_.uniform();
    return {x, y};
  }

 private:
  int p_;
  Rng rng_;
  Eigen::VectorXd at_, gradient_;
  double heading_ = 0.0, path_ = 0.0;
};

PlaneFit fit_or_fail(const std::optional<PlaneFit>& f) {
  EXPECT_TRUE(f.has_value());
  return f.value_or(PlaneFit{});
}

TEST(TrackedPlaneFit, StandingWindowConvergesToTheFullyIteratedFit) {
  for (const int p : {2, 3}) {
    Walk walk(p, testing_seed(11) + p);
    SlidingPlaneFit window(p);
    std::vector<PlaneSample> samples;
    for (int j = 0; j < 360; ++j) {
      samples.push_back(walk.next());
      window.push_back(samples.back().position, samples.back().value);
    }
    PlaneFit tracked, previous;
    ASSERT_TRUE(window.track_into(tracked));
    for (int it = 0; it < 100; ++it) {
      previous = tracked;
      ASSERT_TRUE(window.track_into(tracked));
    }
    // Converged: the last step moved the plane by rounding only.
    EXPECT_LE((tracked.gradient - previous.gradient).norm(), 1e-12 * tracked.gradient.norm()) << "p = " << p;
    PlaneFitOptions many;
    many.robust_iterations = 100;
    const PlaneFit iterated = fit_or_fail(fit_plane(samples, many));
    EXPECT_LE((tracked.gradient - iterated.gradient).norm(), 1e-9 * iterated.gradient.norm()) << "p = " << p;
    EXPECT_NEAR(tracked.intercept, iterated.intercept, 1e-9 * std::abs(iterated.intercept)) << "p = " << p;
    EXPECT_NEAR(tracked.residual_scale, iterated.residual_scale, 1e-9 * iterated.residual_scale) << "p = " << p;
  }
}

struct Errors {
  std::vector<Eigen::VectorXd> tracked, reference, least_squares;
};

// 300 windows of 3 m (180 samples), tracked every control step (3 samples), each window's last fit
// compared with the reference and least squares on the same samples.
Errors slide(int p, std::uint64_t seed) {
  Walk walk(p, seed);
  SlidingPlaneFit window(p);
  std::deque<PlaneSample> samples;
  PlaneFitOptions plain;
  plain.robust_iterations = 0;
  Errors e;
  PlaneFit tracked;
  for (int w = 0; w < 300; ++w) {
    for (int step = 0; step < 60; ++step) {
      for (int j = 0; j < 3; ++j) {
        samples.push_back(walk.next());
        window.push_back(samples.back().position, samples.back().value);
        if (samples.size() > 180) samples.pop_front(), window.pop_front();
      }
      if (samples.size() >= 60) {
        EXPECT_TRUE(window.track_into(tracked));
      }
    }
    const std::vector<PlaneSample> now(samples.begin(), samples.end());
    e.tracked.push_back(tracked.gradient - walk.gradient());
    e.reference.push_back(fit_or_fail(fit_plane(now)).gradient - walk.gradient());
    e.least_squares.push_back(fit_or_fail(fit_plane(now, plain)).gradient - walk.gradient());
  }
  return e;
}

double mean_squared(const std::vector<Eigen::VectorXd>& errors) {
  double s = 0.0;
  for (const auto& v : errors) s += v.squaredNorm();
  return s / static_cast<double>(errors.size());
}

// Non-inferiority of `candidate` against `reference` in mean squared error (margin 5 %, 3 s.e. of
// the paired difference of squared errors): the excess over the margin, in units of that s.e.
double excess_mse_in_se(const std::vector<Eigen::VectorXd>& candidate, const std::vector<Eigen::VectorXd>& reference) {
  const auto n = static_cast<double>(candidate.size());
  std::vector<double> d(candidate.size());
  double mean = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    d[i] = candidate[i].squaredNorm() - 1.05 * reference[i].squaredNorm();
    mean += d[i] / n;
  }
  double var = 0.0;
  for (const double x : d) var += (x - mean) * (x - mean) / (n - 1.0);
  return mean / std::sqrt(var / n);
}

TEST(TrackedPlaneFit, SlidingIsUnbiasedAndAsAccurateAsTheReferenceFit) {
  for (const int p : {2, 3}) {
    const Errors e = slide(p, testing_seed(2026) + p);
    const auto n = static_cast<double>(e.tracked.size());
    for (int axis = 0; axis < p; ++axis) {
      double mean = 0.0, m2 = 0.0;
      for (const auto& v : e.tracked) mean += v[axis] / n, m2 += v[axis] * v[axis] / n;
      const double se = std::sqrt((m2 - mean * mean) / (n - 1.0));
      EXPECT_LT(std::abs(mean), 3.5 * se) << "p = " << p << ", axis " << axis;
    }
    const double tracked = mean_squared(e.tracked), reference = mean_squared(e.reference);
    std::printf("p = %d: rms gradient error tracked %.4f, reference %.4f, least squares %.4f dB/m\n", p,
                std::sqrt(tracked), std::sqrt(reference), std::sqrt(mean_squared(e.least_squares)));
    EXPECT_LT(excess_mse_in_se(e.tracked, e.reference), 3.0) << "p = " << p;
    // The test can fail: least squares, the fit without the weights, is not as accurate.
    EXPECT_GT(excess_mse_in_se(e.least_squares, e.reference), 3.0) << "p = " << p;
  }
}

TEST(TrackedPlaneFit, RefitsFromScratchWithoutATrackedPlane) {
  Walk walk(2, 7);
  SlidingPlaneFit tracked_window(2), reference_window(2);
  auto push = [&](int count) {
    for (int j = 0; j < count; ++j) {
      const PlaneSample s = walk.next();
      tracked_window.push_back(s.position, s.value), reference_window.push_back(s.position, s.value);
      if (tracked_window.size() > 180) tracked_window.pop_front(), reference_window.pop_front();
    }
  };
  auto expect_reference = [&](const char* when) {
    PlaneFit tracked, reference;
    ASSERT_TRUE(tracked_window.track_into(tracked)) << when;
    ASSERT_TRUE(reference_window.fit_into(reference)) << when;
    EXPECT_EQ(tracked.gradient, reference.gradient) << when;
    EXPECT_EQ(tracked.intercept, reference.intercept) << when;
    EXPECT_EQ(tracked.residual_scale, reference.residual_scale) << when;
  };
  push(180);
  expect_reference("first fit");
  push(3);
  PlaneFit step;
  ASSERT_TRUE(tracked_window.track_into(step));  // a tracking step
  push(91);  // 182 pushes and pops since: more than half of the 180 samples turned over
  expect_reference("window turned over");
  tracked_window.clear(), reference_window.clear();
  push(180);
  expect_reference("after clear");
}

}  // namespace
}  // namespace rftaxis::optim
