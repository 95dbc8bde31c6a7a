#include "paper_rate_claim.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "rftaxis/experiment/sa_rate.hpp"

namespace rftaxis::cli {
namespace {

template <class T>
auto printf_arg(T v) {
  if constexpr (std::is_integral_v<T>)
    return static_cast<double>(v);
  else
    return v;
}
template <class... Args>
std::string fmt(const char* f, Args... args) {
  char b[256];
  std::snprintf(b, sizeof b, f, printf_arg(args)...);
  return b;
}

}  // namespace

// Slope of log RMS error vs log k on the noisy quadratic (p = 2, lambda = 1, sigma = 1, n = 1):
// experiment::measure_sa_rate (shared with tests/optim/sa_rate_test.cpp) gives the slope of
// log MSE; the RMS error's slope is half of it, and so are its jackknife s.e. and theory's bound.
// The tolerance is fixed before the run: theory's bound on the finite-horizon offset (computed from
// the gains and the horizon alone, experiment::sa_rate_theory) plus 4 s.e. of the measurement. It
// does not use the exact recursion (*): a tolerance |exact - theory| + 4 s.e. (before issue 26)
// grew with the very offset the claim tests, and passed a schedule that does not reach the rate.
Claim rate_claim(const RateClaimSetup& c) {
  experiment::SaRateOptions r;
  r.sa.gains = optim::GainSchedule{c.a, c.big_a, c.alpha, 1.0, c.gamma};
  r.sa.iterations = c.iterations;
  r.sa.max_consecutive_holds = 1000000;
  r.sa.min_packets = 1;
  r.x0 = Eigen::VectorXd::Constant(2, 2.0);
  // Checkpoints log-spaced over [iterations/10, iterations].
  for (int i = 0; i <= 10; ++i)
    r.checkpoints.push_back(static_cast<int>(std::lround(c.iterations / 10.0 * std::pow(10.0, i / 10.0))));
  r.runs = c.runs;
  r.seed = 606;
  r.jackknife_groups = 20;
  const experiment::SaRateTheory theory = experiment::sa_rate_theory(r);  // before the run
  const double target = theory.slope / 2, bound = theory.bound / 2;
  const experiment::SaRateResult m = experiment::measure_sa_rate(r);
  const double measured = m.slope / 2, se = m.slope_se / 2;
  const double exact_slope = experiment::log_log_slope(r.checkpoints, experiment::exact_sa_mse(r)) / 2;
  const double tol = bound + 4 * se;
  const bool exact_inside = std::abs(exact_slope - target) <= bound;
  const bool pass = theory.applies && exact_inside && std::abs(measured - target) <= tol;
  std::string tolerance =
      theory.applies
          ? fmt("theory's bound on a finite horizon %.4f (first order %.4f x2, transient %.1e) + 4 s.e. = %.3f", bound,
                theory.first_order / 2, theory.transient / 2, tol) +
                fmt("; exact recursion within the bound: %s", exact_inside ? "yes" : "NO")
          : "none: the theory does not apply here (" + theory.why_not + ")";
  return {
      fmt("Rate |x_k - x*| ~ k^(-beta/2), beta = alpha - 2 gamma, at (alpha, gamma) = (%.3g, %.3g)", c.alpha, c.gamma) +
          (std::abs(c.alpha - 1) < 1e-12 && std::abs(c.gamma - 1.0 / 6) < 1e-12 ? ": the optimum k^(-1/3)" : ""),
      fmt("slope %.3f (exact second-moment recursion at this k: %.3f)", target, exact_slope),
      fmt("slope %.3f (jackknife s.e. %.3f)", measured, se),
      tolerance,
      pass,
      fmt("noisy quadratic p = 2, lambda = 1, sigma = 1, CD n = 1, a = %.3g, A = %.3g", c.a, c.big_a) +
          fmt(", %.0f runs, k in [%.0f, %.0f], seed 606", c.runs, c.iterations / 10.0, c.iterations)};
}

}  // namespace rftaxis::cli
