// The log-distance peak fit (seek::fit_log_distance_peak, docs/continuous.md "The estimate").
// Geometry as the robot leaves it after accepting a peak: an approach leg, a 10 m orbit on the
// up-slope edge of the field's flat part near the node (where the shadowing tilt pushes it) and the
// 4 m ring of the peak check. The fit's model is the robot's own (a soft core s profiled over
// fixed candidates), never the world's d0:
//  - On an exact field of the model's own shape (core 0.5 m, plus a tilt) the field's maximum is
//    far from the node, the fit's position within the 1 cm grid of it.
//  - On worlds whose near field differs from every candidate (ns-3's flat top inside d0 in
//    {0.5, 1, 2} m, and the law continued to 0.1 m) the noise-free error stays within a quarter of
//    the 1 m success radius (the budget for model error: the target is half the radius,
//    and the noise needs the other quarter).
//  - With i.i.d. Gaussian noise and the core known its mean squared position error meets the
//    Cramer-Rao bound of the model (position, level, exponent and tilt unknown) within the sampling
//    error of 200 trials, the Huber weights costing at most their 5 % efficiency.
//  - Frozen ground multipath (skewed, heavy lower tail, correlated): the fit stays unbiased, the
//    mean error over independent realisations within 3.5 of its standard errors of zero.
//  - A peak outside the search ball, or a valley, gives no fit.
#include <gtest/gtest.h>

#include "testing_seed.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/radio/fading.hpp"
#include "rftaxis/seek/peak_fit.hpp"

namespace rftaxis::seek {
namespace {

using rftaxis::testing::testing_seed;

constexpr double kCore = 0.5, kExponent = 3.0, kLevel = -40.0;
const Eigen::Vector2d kNode(0.2, -0.1), kTilt(0.5, -0.4), kOrbit(1.0, -0.9);  // orbit centre: the flat part's edge

// The model's own shape: a soft core of radius kCore.
double law_db(const Eigen::Vector2d& x, const Eigen::Vector2d& node) {
  return kLevel - 5.0 * kExponent * std::log10((x - node).squaredNorm() + kCore * kCore) + kTilt.dot(x - kOrbit);
}

// ns-3's flat top inside d0, or (flat = false) the law continued down to d_min = 0.1 m.
double world_db(const Eigen::Vector2d& x, double d0, bool flat) {
  const double d = flat ? std::max((x - kNode).norm(), d0) : std::max((x - kNode).norm(), 0.1);
  return kLevel - 10.0 * kExponent * std::log10(d / d0) + kTilt.dot(x - kOrbit);
}

// Positions every 1/60 m of path (0.5 m/s, 30 packets/s).
std::vector<Eigen::Vector2d> robot_positions() {
  std::vector<Eigen::Vector2d> out;
  const double ds = 0.5 / 30.0;
  for (double s = 0; s < 8.0; s += ds) out.emplace_back(kOrbit.x() - 8.0 + s, kOrbit.y() + 0.6);  // approach
  for (double s = 0; s < 10.0; s += ds) {  // orbit, radius 0.35 m
    const double a = s / 0.35;
    out.push_back(kOrbit + 0.35 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  for (double s = 0; s < 2 * kPi * 4.0; s += ds) {  // the ring, R = 4 m
    const double a = s / 4.0;
    out.push_back(kOrbit + 4.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

std::vector<optim::PlaneSample> sampled(const std::function<double(const Eigen::Vector2d&)>& f) {
  std::vector<optim::PlaneSample> out;
  for (const auto& x : robot_positions()) out.push_back({x, f(x)});
  return out;
}

PeakFitOptions options() {
  PeakFitOptions o;  // the default core candidates: the robot's assumption
  o.radius_m = 5.5;
  o.max_samples = 100000;  // no thinning: the bound below is for exactly these samples
  return o;
}

TEST(PeakFit, ExactFieldRecoversTheNodeNotTheFlatTopEdge) {
  const auto samples = sampled([](const Eigen::Vector2d& x) { return law_db(x, kNode); });
  const auto fit = fit_log_distance_peak(samples, kOrbit, options());
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT((fit->position - kNode).norm(), 0.01 * std::sqrt(2.0));  // the final 1 cm grid
  EXPECT_DOUBLE_EQ(fit->core_m, kCore);
  EXPECT_NEAR(fit->exponent, kExponent, 0.02);
  EXPECT_NEAR(fit->tilt_db_per_m.x(), kTilt.x(), 0.01);
  EXPECT_NEAR(fit->tilt_db_per_m.y(), kTilt.y(), 0.01);
}

TEST(PeakFit, WorldsWithAnotherNearFieldStayWithinTheModelErrorBudget) {
  for (const double d0 : {0.5, 1.0, 2.0}) {
    for (const bool flat : {true, false}) {
      const auto samples = sampled([&](const Eigen::Vector2d& x) { return world_db(x, d0, flat); });
      const auto fit = fit_log_distance_peak(samples, kOrbit, options());
      ASSERT_TRUE(fit.has_value()) << "d0 " << d0 << (flat ? " flat" : " continued");
      EXPECT_LT((fit->position - kNode).norm(), 0.25) << "d0 " << d0 << (flat ? " flat" : " continued");
    }
  }
}

// The Cramer-Rao bound on the position block: sigma^2 [(J'J)^-1]_qq, J the model's Jacobian in
// (q, c, n, b) at the truth.
double position_crb_m2(const std::vector<Eigen::Vector2d>& xs, double sigma_db) {
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(6, 6);
  for (const auto& x : xs) {
    if ((x - kOrbit).norm() > options().radius_m) continue;
    const Eigen::Vector2d d = x - kNode;
    const double r2 = d.squaredNorm() + kCore * kCore;
    Eigen::VectorXd j(6);
    j.head<2>() = 10.0 * kExponent / std::log(10.0) * d / r2;
    j[2] = 1.0;
    j[3] = -5.0 * std::log10(r2);
    j.tail<2>() = x - kOrbit;
    info += j * j.transpose();
  }
  return sigma_db * sigma_db * info.inverse().topLeftCorner<2, 2>().trace();
}

TEST(PeakFit, GaussianNoiseMeetsTheCramerRaoBound) {
  const double sigma = 3.0;
  const int trials = 200;
  Rng rng(testing_seed(20261215));
  double sum2 = 0.0;
  PeakFitOptions known = options();
  known.core_radii_m = {kCore};  // the bound is for the model with its core known
  for (int t = 0; t < trials; ++t) {
    const auto samples = sampled([&](const Eigen::Vector2d& x) { return law_db(x, kNode) + rng.normal(0.0, sigma); });
    const auto fit = fit_log_distance_peak(samples, kOrbit, known);
    ASSERT_TRUE(fit.has_value());
    sum2 += (fit->position - kNode).squaredNorm();
  }
  const double mse = sum2 / trials, crb = position_crb_m2(robot_positions(), sigma);
  // The mean of 200 squared errors of two components has a relative s.e. of about 1/sqrt(200);
  // 4 s.e. either side, and the Huber fit may lose its 5 % efficiency.
  const double se = 1.0 / std::sqrt(static_cast<double>(trials));
  RecordProperty("rms_error_mm", static_cast<int>(1000 * std::sqrt(mse)));
  RecordProperty("crb_mm", static_cast<int>(1000 * std::sqrt(crb)));
  EXPECT_GT(mse / crb, 1.0 - 4 * se) << "rms " << std::sqrt(mse) << " m, bound " << std::sqrt(crb) << " m";
  EXPECT_LT(mse / crb, (1.0 + 4 * se) / 0.95) << "rms " << std::sqrt(mse) << " m, bound " << std::sqrt(crb) << " m";
}

// Frozen ground multipath (Rayleigh in dB: mean -2.5 dB, s.d. 5.6 dB, a heavy lower tail, correlated
// over ~lambda/2): a constant offset goes into the level, and a fading field independent of the
// geometry shifts the fitted position by a zero-mean amount. Over independent realisations the mean
// error vector must be within 3.5 of its own standard errors of zero in each axis (a two-sided test at
// ~0.05 % per axis if the fit is unbiased; a bias of a tenth of the rms error would show).
TEST(PeakFit, FrozenMultipathLeavesTheFitUnbiased) {
  const double lambda = 0.125;
  radio::FadingSpec spec;
  spec.model = radio::FadingSpec::Model::kMultipath;
  const std::uint64_t seed = testing_seed(515);
  const int trials = 60;
  std::vector<Eigen::Vector2d> errors;
  for (int r = 0; r < trials; ++r) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(r)));
    const auto fading = radio::MultipathFading::realize(spec, lambda, 2, Vec3(-30, 0, 0), rng);
    const auto samples =
        sampled([&](const Eigen::Vector2d& x) { return law_db(x, kNode) + fading.gain_db(Vec3(x.x(), x.y(), 0)); });
    const auto fit = fit_log_distance_peak(samples, kOrbit, options());
    if (fit) errors.push_back(fit->position - kNode);
  }
  // A fit that finds its best position on the edge of the search ball reports none (the robot
  // then keeps the orbit's centroid); on these samples that must stay the exception.
  EXPECT_GE(errors.size(), 0.9 * trials) << "seed " << seed;
  const auto n = static_cast<double>(errors.size());
  for (int axis = 0; axis < 2; ++axis) {
    double mean = 0.0, ss = 0.0;
    for (const auto& e : errors) mean += e[axis] / n;
    for (const auto& e : errors) ss += (e[axis] - mean) * (e[axis] - mean);
    const double sd = std::sqrt(ss / (n - 1));
    EXPECT_LT(std::abs(mean), 3.5 * sd / std::sqrt(n))
        << "axis " << axis << ": mean error " << mean << " m, s.d. " << sd << " m, seed " << seed;
  }
}

// The default search refines every reweighting pass locally (5 cm, then 1 cm, +-3 steps re-centred
// until the best point is inside) where the reference searches the whole ball again. Under frozen
// multipath, whose cost surface has local minima, it must be as accurate: over independent
// realisations its mean squared position error at most 5 % above the reference's (the margin of
// the CRB test's Huber efficiency) plus 3 standard errors of the paired difference.
TEST(PeakFit, LocalRefinementIsAsAccurateAsTheFullSearch) {
  const double lambda = 0.125;
  radio::FadingSpec spec;
  spec.model = radio::FadingSpec::Model::kMultipath;
  const std::uint64_t seed = testing_seed(1216);
  PeakFitOptions full = options();
  full.full_search_every_pass = true;
  std::vector<double> excess;  // squared error of the default search minus 1.05 x the reference's
  double local2 = 0.0, full2 = 0.0;
  for (int r = 0; r < 60; ++r) {
    Rng rng(derive_seed(seed, static_cast<std::uint64_t>(r)));
    const auto fading = radio::MultipathFading::realize(spec, lambda, 2, Vec3(-30, 0, 0), rng);
    const auto samples = sampled([&](const Eigen::Vector2d& x) {
      return law_db(x, kNode) + fading.gain_db(Vec3(x.x(), x.y(), 0)) + rng.normal(0.0, 2.0);
    });
    const auto a = fit_log_distance_peak(samples, kOrbit, options());
    const auto b = fit_log_distance_peak(samples, kOrbit, full);
    if (!a || !b) continue;
    const double ea = (a->position - kNode).squaredNorm(), eb = (b->position - kNode).squaredNorm();
    local2 += ea, full2 += eb;
    excess.push_back(ea - 1.05 * eb);
  }
  ASSERT_GE(excess.size(), 54u) << "seed " << seed;
  const auto n = static_cast<double>(excess.size());
  double mean = 0.0, ss = 0.0;
  for (const double d : excess) mean += d / n;
  for (const double d : excess) ss += (d - mean) * (d - mean);
  const double se = std::sqrt(ss / (n - 1) / n);
  std::printf("rms position error: local refinement %.4f m, full search %.4f m (%d fits)\n", std::sqrt(local2 / n),
              std::sqrt(full2 / n), static_cast<int>(n));
  EXPECT_LT(mean, 3.0 * se) << "rms error local " << std::sqrt(local2 / n) << " m, full " << std::sqrt(full2 / n)
                            << " m, seed " << seed;
}

TEST(PeakFit, NoFitWhenThePeakIsElsewhereOrThereIsNone) {
  const Eigen::Vector2d far = kOrbit + Eigen::Vector2d(3.0, 0.0);
  EXPECT_FALSE(fit_log_distance_peak(sampled([&](const Eigen::Vector2d& x) { return law_db(x, far); }), kOrbit,
                                     options()));
  EXPECT_FALSE(fit_log_distance_peak(sampled([](const Eigen::Vector2d& x) { return -law_db(x, kNode); }), kOrbit,
                                     options()));
  EXPECT_FALSE(fit_log_distance_peak(std::vector<optim::PlaneSample>(10, {Eigen::Vector2d(0, 0), -40.0}), kOrbit,
                                     options()));
}

}  // namespace
}  // namespace rftaxis::seek
