// Continuous taxis: the fading bias of the windowed plane fit shrinks with the window length
// (docs/continuous.md). A ground robot's samples along a weaving path see the frozen multipath as a
// bias; its along-track slope error is that of a least-squares line through correlated noise,
// b = (12 / W^3) int_0^W (s - W/2) F(s) ds, so E b^2 = (144 / W^6) int int (s - W/2)(t - W/2) R(s - t).
// With an integrable correlation R this is 12 (int R) / W^3: RMS ~ W^(-3/2). Rayleigh fading in dB
// is not quite integrable: the field correlation is J0(k tau) (isotropic scattering), the dB
// covariance (10/ln 10)^2 Li2(J0^2) ~ (10/ln 10)^2 / (pi k tau) far out, and the 1/tau tail adds a
// logarithm: E b^2 ~ W^-3 (ln(k W) + c), c = O(1) from the short-range part. The test fits the
// slope of log RMS on log W over W = 4..32 m (>= 2.7 weave periods, >= 32 lambda: the asymptotic
// regime) and compares it with the same fit of that law: c = 0 gives -1.42 (the bare -3/2 plus
// the log's 1/(2 ln kW)); the tolerance is 4 jackknife s.e. (over the fading realisations, which
// all windows share) plus the law's spread for c in [-1, 1]. Seeds 1..10 and 77 (the one used):
// slopes -1.39 .. -1.45, s.e. 0.017, all within 1.6 s.e. of -1.42 and all above -3/2.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "rftaxis/core/units.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/optim/plane_fit.hpp"
#include "rftaxis/radio/fading.hpp"
#include "rftaxis/seek/continuous.hpp"

namespace rftaxis::seek {
namespace {

// Squared along-track slope errors, one per fading realisation, of the plane fit over a window of
// W metres of the weaving path.
std::vector<double> squared_slope_errors(double window_m, int realisations) {
  const double lambda = 0.125, amplitude = 0.3, period = 1.5, spacing = 0.5 / 30.0;  // 0.5 m/s, 30 Hz
  radio::FadingSpec spec;
  spec.model = radio::FadingSpec::Model::kMultipath;
  std::vector<double> out;
  for (int r = 0; r < realisations; ++r) {
    Rng rng(derive_seed(77, static_cast<std::uint64_t>(r)));
    const auto fading = radio::MultipathFading::realize(spec, lambda, 2, Vec3(-30, 0, 0), rng);
    std::vector<optim::PlaneSample> samples;
    for (double s = 0; s <= window_m; s += spacing) {
      const double y = amplitude * std::sin(2 * kPi * s / period);
      const Eigen::Vector2d x(s, y);
      samples.push_back({x, 1.0 * s + fading.gain_db(Vec3(s, y, 0))});  // true slope 1 dB/m along x
    }
    const auto fit = optim::fit_plane(samples);
    if (!fit.has_value()) {  // ASSERT_* cannot return a value: fail and stop here instead
      ADD_FAILURE() << "fit_plane gave no fit, W = " << window_m << ", realisation " << r;
      return {};
    }
    out.push_back(std::pow(fit->gradient.x() - 1.0, 2));
  }
  return out;
}

TEST(ContinuousTaxis, FadingBiasShrinksWithWindowLength) {
  const double k = 2 * kPi / 0.125;  // wavenumber at lambda = 0.125 m
  const int realisations = 1000;
  const std::vector<double> windows{4, 8, 16, 32};  // >= 2.7 weave periods and >= 32 lambda
  std::vector<std::vector<double>> e;
  for (double w : windows) e.push_back(squared_slope_errors(w, realisations));
  ASSERT_EQ(e.back().size(), static_cast<std::size_t>(realisations));
  std::vector<double> log_w, sum(windows.size(), 0.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    log_w.push_back(std::log(windows[i]));
    for (double v : e[i]) sum[i] += v;
  }
  // Slope of log RMS error on log W, without realisation `skip` (-1: with all of them).
  auto slope_without = [&](int skip) {
    std::vector<double> log_rms;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      const double ms = skip < 0 ? sum[i] / realisations : (sum[i] - e[i][static_cast<std::size_t>(skip)]) / (realisations - 1);
      log_rms.push_back(0.5 * std::log(ms));
    }
    return experiment::ols_slope(log_w, log_rms);
  };
  const double slope = slope_without(-1);
  std::vector<double> loo;
  for (int r = 0; r < realisations; ++r) loo.push_back(slope_without(r));
  const auto jack = experiment::sample_moments(loo);
  // Jackknife s.e. (the same realisations serve every window, so the points are correlated).
  const double se = std::sqrt((realisations - 1.0) * (realisations - 1.0) / realisations * jack.variance);
  // Theory: MSE ~ W^-3 (ln(k W) + c); its slope over the same windows, for c = 0 and c = +-1.
  auto theory = [&](double c) {
    std::vector<double> log_rms;
    for (double w : windows) log_rms.push_back(0.5 * std::log(std::pow(w, -3.0) * (std::log(k * w) + c)));
    return experiment::ols_slope(log_w, log_rms);
  };
  const double expected = theory(0.0);
  const double model = std::max(std::abs(theory(-1.0) - expected), std::abs(theory(1.0) - expected));
  EXPECT_NEAR(slope, expected, 4 * se + model)
      << "slope of log RMS on log W over [4, 32] m; -3/2 with the log correction: " << expected << ", s.e. " << se;
  // The log correction is real: the measured slope is shallower than the bare -3/2.
  EXPECT_GT(slope, -1.5) << "s.e. " << se;
}

// The peak check on exact fields, sampled on a dense polar grid (uniform in area) around the centre.
std::vector<optim::PlaneSample> polar_samples(const std::function<double(const Eigen::Vector2d&)>& f) {
  std::vector<optim::PlaneSample> out;
  for (double r = 0.05; r <= 6.0; r += 0.05)
    for (int k = 0, n = static_cast<int>(2 * kPi * r / 0.05); k < n; ++k) {
      const double a = 2 * kPi * (k + 0.5) / n;
      const Eigen::Vector2d x(r * std::cos(a), r * std::sin(a));
      out.push_back({x, f(x)});
    }
  return out;
}

// A node whose level falls monotonically with distance (log-distance, flat inside d0 = 1 m), a
// distance delta from the centre: inner samples are within R/3 + delta of it, ring samples at least
// 2R/3 - delta away, so the check is at least 10 gamma log10((2R/3 - delta) / max(R/3 + delta, d0)).
TEST(PeakCheck, ANodeStandsOutByTheLogDistanceDrop) {
  const double gamma = 3.0, R = 4.0;
  for (double delta : {0.0, 0.5}) {
    const Eigen::Vector2d node(delta, 0.0);
    const auto samples = polar_samples([&](const Eigen::Vector2d& x) {
      return -10 * gamma * std::log10(std::max((x - node).norm(), 1.0));
    });
    const auto p = peak_prominence_db(samples, Eigen::Vector2d::Zero(), R, 40);
    ASSERT_TRUE(p.has_value());
    const double bound = 10 * gamma * std::log10((2 * R / 3 - delta) / std::max(R / 3 + delta, 1.0));
    EXPECT_GE(*p, bound) << "delta " << delta;
  }
}

// A wall's shadow edge through the centre (+8 dB on one side) with the node's slope beyond it is a
// cliff, not a peak: the high side's sectors are above the disc's mean (which mixes both sides).
TEST(PeakCheck, AWallEdgeIsNotAPeak) {
  const auto samples = polar_samples([](const Eigen::Vector2d& x) { return (x.x() > 0 ? 8.0 : 0.0) + 1.0 * x.x(); });
  const auto p = peak_prominence_db(samples, Eigen::Vector2d::Zero(), 4.0, 40);
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(*p, 0.0);
}

// A broad bump (shadowing-like: height H, width w): the disc is at most H, every ring sample at
// least H exp(-(4R/3)^2 / 2w^2): the check is at most H (1 - exp(-(4R/3)^2 / 2w^2)), below 6 dB.
TEST(PeakCheck, AShadowingBumpIsBelowTheThreshold) {
  const double H = 3.0, w = 3.0, R = 4.0;
  const auto samples =
      polar_samples([&](const Eigen::Vector2d& x) { return H * std::exp(-x.squaredNorm() / (2 * w * w)); });
  const auto p = peak_prominence_db(samples, Eigen::Vector2d::Zero(), R, 40);
  ASSERT_TRUE(p.has_value());
  EXPECT_LE(*p, H * (1 - std::exp(-std::pow(4 * R / 3, 2) / (2 * w * w))));
  EXPECT_LT(*p, 6.0);
  // Sign: for a minimised objective the same field is a pit, no peak at all.
  const auto pit = peak_prominence_db(samples, Eigen::Vector2d::Zero(), R, 40, -1.0);
  ASSERT_TRUE(pit.has_value());
  EXPECT_LT(*pit, 0.0);
}

// Heard on half the ring only (three sectors): not enough to judge; the robot must drive the ring.
TEST(PeakCheck, TooFewSectorsHeardIsNoAnswer) {
  auto samples = polar_samples([](const Eigen::Vector2d& x) { return -x.norm(); });
  std::erase_if(samples, [](const optim::PlaneSample& s) { return s.position.norm() > 2.0 && s.position.y() < 0; });
  EXPECT_FALSE(peak_prominence_db(samples, Eigen::Vector2d::Zero(), 4.0, 40).has_value());
}

}  // namespace
}  // namespace rftaxis::seek
