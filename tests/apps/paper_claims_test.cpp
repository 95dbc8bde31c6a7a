// The rate claims of `rftaxis paper` (apps/rftaxis/paper_rate_claim.cpp) are judged against a
// tolerance fixed before the run: theory's own bound on a finite horizon (experiment::sa_rate_theory)
// plus 4 s.e. of the measurement (issue 26, item 5).
#include <gtest/gtest.h>

#include <cmath>

#include "paper_rate_claim.hpp"
#include "rftaxis/experiment/sa_rate.hpp"

namespace rftaxis::cli {
namespace {

// The three schedules the paper checks, at --quick's size: each passes.
TEST(PaperRateClaim, TheShippedSchedulesPass) {
  for (const RateClaimSetup& s :
       {RateClaimSetup{1.0, 1.0 / 6.0, 1.0, 0.0, 100, 1000}, RateClaimSetup{0.602, 0.101, 2.0, 10.0, 100, 1000},
        RateClaimSetup{0.9, 0.15, 2.0, 10.0, 100, 1000}}) {
    const Claim c = rate_claim(s);
    EXPECT_TRUE(c.pass) << c.claim << ": " << c.simulation << " vs " << c.theory << "; " << c.tolerance;
  }
}

// alpha = 1 with 2 a lambda = 0.4 < beta = 2/3: the MSE falls like k^(-2 a lambda) = k^-0.4, not
// k^-beta (Fabian 1968's condition fails), so the claim k^(-beta/2) must FAIL. The tolerance of
// before, |exact - theory| + 4 s.e., grew with the offset and let it pass: asserted here too, so
// that this test fails with the old tolerance logic.
TEST(PaperRateClaim, AScheduleThatMissesTheRateFailsWhereTheOldToleranceLetItPass) {
  const RateClaimSetup s{1.0, 1.0 / 6.0, 0.2, 0.0, 100, 1000};
  const Claim c = rate_claim(s);
  EXPECT_FALSE(c.pass) << c.simulation << " vs " << c.theory << "; " << c.tolerance;
  EXPECT_NE(c.tolerance.find("does not apply"), std::string::npos) << c.tolerance;

  // The old rule, recomputed from the same run: it passes.
  experiment::SaRateOptions r;
  r.sa.gains = optim::GainSchedule{s.a, s.big_a, s.alpha, 1.0, s.gamma};
  r.sa.iterations = s.iterations;
  r.sa.max_consecutive_holds = 1000000;
  r.sa.min_packets = 1;
  r.x0 = Eigen::VectorXd::Constant(2, 2.0);
  for (int i = 0; i <= 10; ++i)
    r.checkpoints.push_back(static_cast<int>(std::lround(s.iterations / 10.0 * std::pow(10.0, i / 10.0))));
  r.runs = s.runs;
  r.seed = 606;
  r.jackknife_groups = 20;
  const auto m = experiment::measure_sa_rate(r);
  const double target = -(s.alpha - 2 * s.gamma) / 2;
  const double exact = experiment::log_log_slope(r.checkpoints, experiment::exact_sa_mse(r)) / 2;
  const double old_tolerance = std::abs(exact - target) + 4 * m.slope_se / 2;
  EXPECT_LE(std::abs(m.slope / 2 - target), old_tolerance) << "the old rule would have failed it too";
  EXPECT_GT(std::abs(m.slope / 2 - target), 0.1) << "the schedule misses the rate by more than 0.1";
}

// Theory's bound bounds: the exact recursion's slope lies within it, for the shipped schedules at
// both horizons of `rftaxis paper` and for others in the expansion's domain; and it is stated
// before a run (no measurement enters it).
TEST(SaRateTheory, TheExactRecursionLiesWithinTheBound) {
  struct Case {
    double alpha, gamma, a, A;
    int iterations;
  };
  int applied = 0;
  for (const Case& c :
       {Case{1.0, 1.0 / 6.0, 1.0, 0.0, 1000}, Case{1.0, 1.0 / 6.0, 1.0, 0.0, 2000}, Case{0.602, 0.101, 2.0, 10.0, 1000},
        Case{0.602, 0.101, 2.0, 10.0, 2000}, Case{0.9, 0.15, 2.0, 10.0, 1000}, Case{0.9, 0.15, 2.0, 10.0, 2000},
        Case{1.0, 0.1, 2.0, 5.0, 1000}, Case{0.7, 0.1, 1.0, 0.0, 5000}, Case{0.8, 0.2, 3.0, 20.0, 2000}}) {
    experiment::SaRateOptions r;
    r.sa.gains = optim::GainSchedule{c.a, c.A, c.alpha, 1.0, c.gamma};
    r.sa.iterations = c.iterations;
    r.x0 = Eigen::VectorXd::Constant(2, 2.0);
    r.checkpoints = experiment::log_spaced_checkpoints(c.iterations / 10, c.iterations, 11);
    const auto t = experiment::sa_rate_theory(r);
    const double exact = experiment::log_log_slope(r.checkpoints, experiment::exact_sa_mse(r));
    EXPECT_DOUBLE_EQ(t.slope, -(c.alpha - 2 * c.gamma));
    if (!t.applies) continue;
    ++applied;
    EXPECT_LE(std::abs(exact - t.slope), t.bound)
        << "alpha " << c.alpha << " gamma " << c.gamma << " a " << c.a << " A " << c.A << " K " << c.iterations;
    EXPECT_LT(t.bound, 0.25);
  }
  EXPECT_GE(applied, 7);
}

// Outside the expansion's domain the bound is infinite and says why: a transient that has not
// died out (tiny steps), and alpha = 1 with 2 a lambda < 2 beta.
TEST(SaRateTheory, OutsideItsDomainItSaysWhy) {
  experiment::SaRateOptions r;
  r.sa.gains = optim::GainSchedule{0.1, 0.0, 0.602, 1.0, 0.101};
  r.sa.iterations = 1000;
  r.x0 = Eigen::VectorXd::Constant(2, 2.0);
  r.checkpoints = experiment::log_spaced_checkpoints(100, 1000, 11);
  auto t = experiment::sa_rate_theory(r);
  EXPECT_FALSE(t.applies);
  EXPECT_TRUE(std::isinf(t.bound));
  EXPECT_NE(t.why_not.find("transient"), std::string::npos) << t.why_not;
  r.sa.gains = optim::GainSchedule{0.5, 0.0, 1.0, 1.0, 1.0 / 6.0};  // 2 a = 1 < 2 beta = 4/3
  t = experiment::sa_rate_theory(r);
  EXPECT_FALSE(t.applies);
  EXPECT_NE(t.why_not.find("y_k"), std::string::npos) << t.why_not;
}

}  // namespace
}  // namespace rftaxis::cli
