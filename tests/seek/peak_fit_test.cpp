// The log-distance peak fit (seek::fit_log_distance_peak, docs/continuous.md "The estimate").
// Geometry as the robot leaves it after accepting a peak: an approach leg, a 10 m orbit on the up-slope
// edge of the flat top (where the shadowing tilt pushes it) and the 4 m ring of the peak check.
//  - On an exact field (law flat inside d0 = 1 m, plus a tilt) the field's own maximum is a full metre
//    from the node, the fit's position within 1 cm of it.
//  - With i.i.d. Gaussian noise its mean squared position error meets the Cramer-Rao bound of the
//    model (position, level, exponent and tilt all unknown) within the sampling error of 200 trials,
//    the Huber weights costing at most their 5 % efficiency.
//  - A peak outside the search ball, or a valley, gives no fit.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <functional>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/radio/fading.hpp"
#include "rftaxis/seek/peak_fit.hpp"

namespace rftaxis::seek {
namespace {

constexpr double kD0 = 1.0, kExponent = 3.0, kLevel = -40.0;
const Eigen::Vector2d kNode(0.2, -0.1), kTilt(0.5, -0.4), kOrbit(1.0, -0.9);  // orbit centre: the flat top's edge

double law_db(const Eigen::Vector2d& x, const Eigen::Vector2d& node) {
  return kLevel - 10.0 * kExponent * std::log10(std::max((x - node).norm(), kD0) / kD0) + kTilt.dot(x - kOrbit);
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
  PeakFitOptions o;
  o.reference_distance_m = kD0;
  o.radius_m = 5.5;
  o.max_samples = 100000;  // no thinning: the bound below is for exactly these samples
  return o;
}

TEST(PeakFit, ExactFieldRecoversTheNodeNotTheFlatTopEdge) {
  const auto samples = sampled([](const Eigen::Vector2d& x) { return law_db(x, kNode); });
  // The bias the fit removes: the highest sample sits on the far edge of the flat top.
  const optim::PlaneSample* top = &samples.front();
  for (const auto& s : samples)
    if (s.value > top->value) top = &s;
  EXPECT_GT((top->position - kNode).norm(), 0.9);
  const auto fit = fit_log_distance_peak(samples, kOrbit, options());
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT((fit->position - kNode).norm(), 0.01);
  EXPECT_NEAR(fit->exponent, kExponent, 0.02);
  EXPECT_NEAR(fit->tilt_db_per_m.x(), kTilt.x(), 0.01);
  EXPECT_NEAR(fit->tilt_db_per_m.y(), kTilt.y(), 0.01);
}

// The Cramer-Rao bound on the position block: sigma^2 [(J'J)^-1]_qq, J the model's Jacobian in
// (q, c, n, b) at the truth.
double position_crb_m2(const std::vector<Eigen::Vector2d>& xs, double sigma_db) {
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(6, 6);
  for (const auto& x : xs) {
    if ((x - kOrbit).norm() > options().radius_m) continue;
    const Eigen::Vector2d d = x - kNode;
    const double r = d.norm();
    Eigen::VectorXd j(6);
    j.head<2>() = r > kD0 ? Eigen::Vector2d(10.0 * kExponent / std::log(10.0) * d / (r * r)) : Eigen::Vector2d::Zero();
    j[2] = 1.0;
    j[3] = -10.0 * std::log10(std::max(r, kD0) / kD0);
    j.tail<2>() = x - kOrbit;
    info += j * j.transpose();
  }
  return sigma_db * sigma_db * info.inverse().topLeftCorner<2, 2>().trace();
}

TEST(PeakFit, GaussianNoiseMeetsTheCramerRaoBound) {
  const double sigma = 3.0;
  const int trials = 200;
  Rng rng(20261215);
  double sum2 = 0.0;
  for (int t = 0; t < trials; ++t) {
    const auto samples = sampled([&](const Eigen::Vector2d& x) { return law_db(x, kNode) + rng.normal(0.0, sigma); });
    const auto fit = fit_log_distance_peak(samples, kOrbit, options());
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

// Frozen ground multipath (Rayleigh in dB: s_F ~ 5.6 dB, correlated over ~lambda/2): the nulls are
// the heavy lower tail Huber weights exist for. Its error stays within twice the Gaussian bound for
// s_F with the sample count cut to the independent ones, path / (lambda/2).
TEST(PeakFit, FrozenMultipathStaysNearTheBound) {
  const double lambda = 0.125, s_f = 5.57;
  radio::FadingSpec spec;
  spec.model = radio::FadingSpec::Model::kMultipath;
  const auto xs = robot_positions();
  const double path_m = static_cast<double>(xs.size()) * 0.5 / 30.0;
  const double inflation = static_cast<double>(xs.size()) / (path_m / (lambda / 2.0));
  const int realisations = 40;
  double sum2 = 0.0;
  for (int r = 0; r < realisations; ++r) {
    Rng rng(derive_seed(515, static_cast<std::uint64_t>(r)));
    const auto fading = radio::MultipathFading::realize(spec, lambda, 2, Vec3(-30, 0, 0), rng);
    const auto samples =
        sampled([&](const Eigen::Vector2d& x) { return law_db(x, kNode) + fading.gain_db(Vec3(x.x(), x.y(), 0)); });
    const auto fit = fit_log_distance_peak(samples, kOrbit, options());
    ASSERT_TRUE(fit.has_value());
    sum2 += (fit->position - kNode).squaredNorm();
  }
  const double rms = std::sqrt(sum2 / realisations), bound = std::sqrt(inflation * position_crb_m2(xs, s_f));
  RecordProperty("rms_error_mm", static_cast<int>(1000 * rms));
  RecordProperty("bound_mm", static_cast<int>(1000 * bound));
  EXPECT_LT(rms, 2.0 * bound) << "rms " << rms << " m, bound " << bound << " m";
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
