// Continuous taxis: the fading bias of the windowed plane fit shrinks with the window length
// (docs/continuous.md). A ground robot's samples along a weaving path see the frozen multipath as a
// bias; its slope error is that of a least-squares line through correlated noise: with fading
// correlated over ~lambda/2, N_eff ~ W / (lambda/2) and the along-track slope error ~ s_F sqrt(12)
// / (W sqrt(N_eff)) ~ W^(-3/2). Over 16x longer windows the RMS error must fall by far more than 4x
// (the theory says 64x; we ask for 8x, which holds with a margin against the finite ensemble).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "rftaxis/core/units.hpp"
#include "rftaxis/optim/plane_fit.hpp"
#include "rftaxis/radio/fading.hpp"
#include "rftaxis/seek/continuous.hpp"

namespace rftaxis::seek {
namespace {

double rms_slope_error(double window_m, int realisations) {
  const double lambda = 0.125, amplitude = 0.3, period = 1.5, spacing = 0.5 / 30.0;  // 0.5 m/s, 30 Hz
  radio::FadingSpec spec;
  spec.model = radio::FadingSpec::Model::kMultipath;
  double sum2 = 0;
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
    EXPECT_TRUE(fit.has_value());
    sum2 += std::pow(fit->gradient.x() - 1.0, 2);
  }
  return std::sqrt(sum2 / realisations);
}

TEST(ContinuousTaxis, FadingBiasShrinksWithWindowLength) {
  const double short_w = rms_slope_error(0.5, 300), mid = rms_slope_error(2.0, 300), long_w = rms_slope_error(8.0, 300);
  EXPECT_LT(mid, short_w);
  EXPECT_LT(long_w, mid);
  EXPECT_LT(long_w, short_w / 8.0) << "W=0.5: " << short_w << " W=2: " << mid << " W=8: " << long_w;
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
  EXPECT_LT(*peak_prominence_db(samples, Eigen::Vector2d::Zero(), R, 40, -1.0), 0.0);
}

// Heard on half the ring only (three sectors): not enough to judge; the robot must drive the ring.
TEST(PeakCheck, TooFewSectorsHeardIsNoAnswer) {
  auto samples = polar_samples([](const Eigen::Vector2d& x) { return -x.norm(); });
  std::erase_if(samples, [](const optim::PlaneSample& s) { return s.position.norm() > 2.0 && s.position.y() < 0; });
  EXPECT_FALSE(peak_prominence_db(samples, Eigen::Vector2d::Zero(), 4.0, 40).has_value());
}

}  // namespace
}  // namespace rftaxis::seek
