#pragma once
// `rftaxis paper`, claims 4-6: the rate |x_k - x*| ~ k^(-beta/2) of central-difference SA on the
// noisy quadratic (experiment::measure_sa_rate), judged against a tolerance fixed before the run.
#include "paper_claims.hpp"

namespace rftaxis::cli {

struct RateClaimSetup {
  double alpha = 1.0, gamma = 1.0 / 6.0;  ///< gain exponents
  double a = 1.0, big_a = 0.0;            ///< step-gain scale a and stability constant A
  int runs = 100, iterations = 1000;      ///< checkpoints log-spaced over [iterations / 10, iterations]
};

/// The claim, its numbers and PASS/FAIL. Tolerance on the measured slope of log RMS error:
/// theory's own bound (experiment::sa_rate_theory, halved for the RMS) + 4 jackknife s.e.; a FAIL
/// also where the theory does not apply at this horizon, or where the exact recursion (*) lies
/// outside theory's bound (the bound would be wrong).
Claim rate_claim(const RateClaimSetup& setup);

}  // namespace rftaxis::cli
