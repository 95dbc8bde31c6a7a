#pragma once
// The rate of convergence of the SA loop, measured: central-difference SA (one packet per point)
// on the noisy quadratic y = -(lambda/2)|x|^2 + sigma z (optimum at 0), over many seeded runs, with
// the mean squared error E|x_k|^2 recorded at checkpoints and the least-squares slope of
// log MSE_k on log k, whose standard error is a jackknife over the runs (MSE_k is strongly
// correlated across k within one run, so a naive OLS s.e. would be far too small).
//
// Theory: f''' = 0, so g_hat = -lambda x + e exactly with e_i ~ N(0, sigma^2 / (2 h_k^2)) i.i.d.,
// and per component the second moment follows exactly
//   s_{k+1} = (1 - a_k lambda)^2 s_k + a_k^2 sigma^2 / (2 h_k^2),  s_0 = x_0i^2;          (*)
// asymptotically s_k ~ C k^-(alpha - 2 gamma) (Fabian 1968; Spall 1992, Prop. 2), for alpha = 1
// provided 2 a lambda > alpha - 2 gamma. exact_sa_mse() evaluates (*) at the checkpoints, so the
// pre-asymptotic offset of a finite horizon is computed, not guessed.
// Used by `rftaxis paper` (claims 4-6) and tests/optim/sa_rate_test.cpp.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "rftaxis/optim/stochastic_approximation.hpp"

namespace rftaxis::experiment {

struct SaRateOptions {
  optim::SaOptions sa;           ///< gains, iteration budget, holds, ...
  Eigen::VectorXd x0;            ///< start (the optimum is the origin)
  double lambda = 1.0;           ///< curvature of the quadratic (> 0)
  double sigma = 1.0;            ///< noise standard deviation per sample (>= 0)
  std::vector<int> checkpoints;  ///< k at which |x_k|^2 is recorded: increasing, in [1, sa.iterations]
  int runs = 400;                ///< independent runs (>= 2); run r draws from Rng(derive_seed(seed, r))
  std::uint64_t seed = 0;
  /// Jackknife groups: 0 = leave one run out; g >= 2 = runs dealt round-robin into g groups,
  /// leave one group out.
  int jackknife_groups = 0;
};

struct SaRateResult {
  std::vector<int> checkpoints;
  std::vector<std::vector<double>> squared_error;  ///< [run][checkpoint] |x_k|^2
  std::vector<double> mse;                         ///< mean over the runs, per checkpoint
  double slope = 0.0;     ///< OLS slope of log MSE_k on log k (theory: -(alpha - 2 gamma))
  double slope_se = 0.0;  ///< its jackknife standard error
};

/// Runs the experiment. Throws Error on invalid options, or if a run ended before the last
/// checkpoint (too many holds).
SaRateResult measure_sa_rate(const SaRateOptions& options);

/// sum_i s_k of (*) over the components of x0, at the checkpoints (gains from options.sa.gains).
std::vector<double> exact_sa_mse(const SaRateOptions& options);

/// `points` checkpoints log-spaced over [from, to] (rounded, duplicates dropped).
std::vector<int> log_spaced_checkpoints(int from, int to, int points);

/// OLS slope of log y on log k.
double log_log_slope(const std::vector<int>& k, const std::vector<double>& y);

}  // namespace rftaxis::experiment
