// Rate of convergence of the SA loop on a smooth noisy quadratic, against beta = alpha - 2 gamma.
//
// Problem: y = -(lambda/2)|x|^2 + sigma z in p = 2, central differences with one packet per
// point. f''' = 0, so g_hat = -lambda x + e exactly, e_i ~ N(0, sigma^2 / (2 h_k^2)) iid, and
// per component  x_{k+1} = (1 - a_k lambda) x_k + a_k e_k,  hence the exact second moment
//   s_{k+1} = (1 - a_k lambda)^2 s_k + a_k^2 sigma^2 / (2 h_k^2),  s_0 = x_0i^2.      (*)
// Asymptotically s_k ~ C k^-(alpha - 2 gamma) = C k^-beta (Fabian 1968; Spall 1992 Prop. 2),
// for alpha = 1 provided 2 a lambda > beta.
//
// Tolerance on the fitted slope of log MSE_k vs log k (k log-spaced over the last decade):
//   |slope_measured + beta| <= |slope_exact + beta| + 4 se_jack
// - slope_exact is the same fit applied to (*): the pre-asymptotic offset of a finite horizon,
//   which is deterministic and computed, not guessed (it shrinks like k^(alpha - 1));
// - se_jack is the leave-one-seed-out jackknife standard error of the measured slope, which
//   accounts for the strong correlation of MSE_k across k within a run (a naive OLS s.e. would
//   not); 4 s.e. leaves a false-alarm probability of order 1e-4 per pair.
// We also check the sharper |slope_measured - slope_exact| <= 4 se_jack, that the horizon is
// long enough for (*) to be near its asymptote (|slope_exact + beta| < 0.03, a check on this
// test's design), and the level MSE_K against s_K within 4 standard errors.
#include "rftaxis/experiment/sa_rate.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/optim/convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace rftaxis::optim {
namespace {

struct RateCase {
  double a, A, alpha, gamma;
};

void PrintTo(const RateCase& c, std::ostream* os) {
  *os << "a=" << c.a << " A=" << c.A << " alpha=" << c.alpha << " gamma=" << c.gamma;
}

constexpr int kSeeds = 400;
constexpr int kIterations = 2000;
constexpr double kSigma = 1.0, kLambda = 1.0, kH = 1.0;

class SaRate : public ::testing::TestWithParam<RateCase> {};

// The measurement itself is experiment::measure_sa_rate (shared with `rftaxis paper`, claims 4-6);
// the exact recursion (*) is written out again here, with the gains spelled out rather than taken
// from GainSchedule, so that a wrong schedule cannot move both sides together.
TEST_P(SaRate, MseSlopeMatchesMinusBeta) {
  const RateCase c = GetParam();
  experiment::SaRateOptions o;
  o.sa.gains = GainSchedule{c.a, c.A, c.alpha, kH, c.gamma};
  o.sa.iterations = kIterations;
  o.sa.sense = Sense::kMaximize;
  o.x0 = Eigen::Vector2d(1.0, -1.0);
  o.lambda = kLambda;
  o.sigma = kSigma;
  o.checkpoints = experiment::log_spaced_checkpoints(kIterations / 10, kIterations, 25);  // the last decade
  o.runs = kSeeds;
  o.seed = 2024;
  o.jackknife_groups = 0;  // leave one seed out
  const std::vector<int>& ks = o.checkpoints;
  const experiment::SaRateResult r = experiment::measure_sa_rate(o);

  // Exact second moment (*), summed over the two components.
  std::vector<double> exact(ks.size());
  {
    double s = 1.0;  // both components start at the same |x0_i| = 1
    std::size_t j = 0;
    for (int k = 0; k < kIterations && j < ks.size(); ++k) {
      const double ak = c.a / std::pow(k + 1.0 + c.A, c.alpha);
      const double hk = kH / std::pow(k + 1.0, c.gamma);
      s = (1 - ak * kLambda) * (1 - ak * kLambda) * s + ak * ak * kSigma * kSigma / (2 * hk * hk);
      if (k + 1 == ks[j]) exact[j++] = 2.0 * s;
    }
  }
  const std::vector<double> library_exact = experiment::exact_sa_mse(o);
  for (std::size_t j = 0; j < ks.size(); ++j) EXPECT_NEAR(library_exact[j], exact[j], 1e-12 * exact[j]) << "k " << ks[j];

  const double slope = r.slope, se = r.slope_se;
  const double beta = check_convergence(c.alpha, c.gamma).beta;
  const double slope_exact = experiment::log_log_slope(ks, exact);
  std::printf("[ rate     ] alpha=%.3f gamma=%.4f: slope %.4f (exact %.4f, -beta %.4f), se %.4f\n",
              c.alpha, c.gamma, slope, slope_exact, -beta, se);
  EXPECT_LT(std::abs(slope_exact + beta), 0.03) << "horizon too short for the asymptotics";
  EXPECT_LE(std::abs(slope + beta), std::abs(slope_exact + beta) + 4.0 * se);
  EXPECT_LE(std::abs(slope - slope_exact), 4.0 * se);

  std::vector<double> last;
  for (const auto& e : r.squared_error) last.push_back(e.back());
  const auto m = experiment::sample_moments(last);
  EXPECT_NEAR(m.mean, exact.back(), 4.0 * m.se_mean);
}

std::string case_name(const ::testing::TestParamInfo<RateCase>& param) {
  static const char* const kNames[] = {"Optimal", "SpallPractical", "Alpha09Gamma015"};
  return kNames[param.index];
}

INSTANTIATE_TEST_SUITE_P(Gains, SaRate,
                         ::testing::Values(RateCase{1.0, 0.0, 1.0, 1.0 / 6.0},  // optimum, beta 2/3
                                           RateCase{2.0, 10.0, 0.602, 0.101},   // Spall, beta 0.4
                                           RateCase{2.0, 10.0, 0.9, 0.15}),     // beta 0.6
                         case_name);

}  // namespace
}  // namespace rftaxis::optim
