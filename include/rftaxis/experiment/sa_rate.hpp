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
#include <string>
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

/// What the theory itself says about the slope of log MSE_k on log k over the checkpoints, before
/// any run: the asymptotic value -beta and a bound on how far a finite horizon may lie from it.
/// Derivation (docs/paper.md, "The rate claims"): (*) has the quasi-stationary solution
///   s*_k = b_k / (2 lambda a_k (1 - y_k)),  b_k = a_k^2 sigma^2 / (2 h_k^2),
///   y_k = lambda a_k / 2 + beta / (2 lambda a_k k)
/// (s_{k+1} - s_k = -(1 - q_k) s_k + b_k with s ~ k^-beta), whose local slope is
///   d ln s* / d ln k = -beta + delta_k,
///   delta_k = alpha (1 + A) / (k + 1 + A) - 2 gamma / (k + 1) + (d y_k / d ln k) / (1 - y_k),
/// and the transient prod_j q_j s_0, q_j = (1 - lambda a_j)^2, whose share R_k of s_k moves the slope
/// by at most R_k (k |ln q_k| + beta). The OLS slope over the checkpoints is a positively weighted
/// mean of local slopes, so |slope - (-beta)| <= bound = 2 max_k |delta_k| + max_k R_k (k |ln q_k| +
/// beta): twice the first-order terms, for the neglected second order (as the bias claim's "next
/// Taylor term x2"). The expansion holds where y_k < 1/2 and R_k <= 0.05 at every checkpoint (for
/// alpha = 1 that needs 2 a lambda > 2 beta); elsewhere `applies` is false and the bound infinite.
struct SaRateTheory {
  double slope = 0.0;  ///< -beta = -(alpha - 2 gamma), the slope of log MSE on log k
  double bound = 0.0;  ///< |finite-horizon slope - slope| <= bound (MSE slope units)
  double first_order = 0.0, transient = 0.0;  ///< max_k |delta_k|, max_k R_k (k |ln q_k| + beta)
  bool applies = false;  ///< the expansion holds at every checkpoint
  std::string why_not;   ///< when it does not: which condition fails, where
};
SaRateTheory sa_rate_theory(const SaRateOptions& options);

/// `points` checkpoints log-spaced over [from, to] (rounded, duplicates dropped).
std::vector<int> log_spaced_checkpoints(int from, int to, int points);

/// OLS slope of log y on log k.
double log_log_slope(const std::vector<int>& k, const std::vector<double>& y);

}  // namespace rftaxis::experiment
