#pragma once
// A regression on spatially correlated residuals, fitted and given intervals as one procedure:
//   1. OLS for beta (calibrate/regression.hpp);
//   2. for each group (node), the residuals' empirical semivariogram and its exponential model
//      with nugget (calibrate/semivariogram.hpp): theta_g = (c0, c1, a);
//   3. Cov(beta_hat) = (X'X)^-1 X' Sigma(theta) X (X'X)^-1 (the sandwich of calibrate/intervals.hpp),
//      Sigma block-diagonal by group;
//   4. intervals by a parametric bootstrap-t (Efron & Tibshirani 1993, ch. 12.5; Davison &
//      Hinkley 1997, sec. 5.2): B surveys are redrawn at the same readings from the fitted model,
//      y* = X beta_hat + S* + e*, S* an exact Gaussian draw of c1 exp(-h/a) at the survey's sites
//      (Cholesky of the site covariance) and e* ~ N(0, c0); steps 1-3 are rerun on each and
//      t*_k = (beta*_k - beta_hat_k) / sd*_k collected. The interval is
//        [beta_hat_k - t*_{(1+c)/2} sd_k,  beta_hat_k - t*_{(1-c)/2} sd_k].
//      This carries the uncertainty of theta (few correlation areas in a room make it large)
//      into the interval, which beta_hat +- z sd does not.
// The semivariogram of OLS residuals is biased: the fitted trend absorbs part of the field, so it
// levels off early and d_c comes out low (by ~15 % median on the test's 9 m x 7 m room). A
// bootstrap bias correction (mean ln theta* - ln theta_hat) was tried and left out: evaluated at
// the biased theta_hat it corrected the range by ~0 and the nugget by +15 %, and did not change
// the coverage (tests/calibrate/coverage_test.cpp).
// For speed the semivariogram of a fit uses at most max_pairs pairs per group (a fixed stride through
// all pairs: a few hundred thousand pairs pin a semivariogram far better than the survey's few
// correlation areas do), and the sandwich is evaluated from per-group sums of a_i a_j' over pairs binned by their
// distance (1 cm bins; a_i = row i of X (X'X)^-1 does not depend on y), so a refit costs one O(n^2)
// pass for the semivariogram and O(bins p^2) for the covariance.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rftaxis/calibrate/intervals.hpp"
#include "rftaxis/calibrate/regression.hpp"
#include "rftaxis/calibrate/semivariogram.hpp"
#include "rftaxis/core/rng.hpp"

namespace rftaxis::calibrate {

struct CorrelatedFitOptions {
  SemivariogramOptions semivariogram;
  double confidence = 0.95;
  int bootstrap_resamples = 200;  ///< B of the bootstrap-t (0: normal intervals beta_hat +- z sd only)
  /// Pairs per group that the semivariogram uses, at most: beyond, every k-th pair of the
  /// enumeration (i < j in reading order), the same pairs in the fit and in every replicate.
  std::size_t max_pairs = 1000000;
  /// Sites above which S* is drawn by the project's cosine-sum shadowing (radio::CorrelatedShadowing,
  /// 4096 components, no band limit) instead of an exact Cholesky draw.
  std::size_t max_cholesky_sites = 3000;
  int threads = 1;  ///< bootstrap replicates in parallel (results identical for any value)
  void validate() const;
};

struct CorrelatedFit {
  OlsResult ols;
  std::vector<std::vector<SemivariogramBin>> semivariograms;  ///< per group
  std::vector<VariogramFit> variograms;                       ///< per group
  std::vector<ExponentialVariogram> models;                   ///< per group: variograms[g].model
  Eigen::MatrixXd covariance;        ///< the sandwich under `models`
  std::vector<Interval> normal;      ///< beta_hat +- z sd
  std::vector<Interval> intervals;   ///< bootstrap-t (= normal when bootstrap_resamples == 0)
  int bootstrap_used = 0;            ///< replicates whose refit succeeded (the others are left out)
  int bootstrap_resamples = 0;       ///< replicates drawn (B; 0: no bootstrap)
  /// How S* was drawn, per group: "cholesky" (exact Gaussian draws) or "spectral" (the cosine sum,
  /// approximate, above max_cholesky_sites sites); empty without a bootstrap.
  std::vector<std::string> bootstrap_draws;
  /// Effective number of independent readings per group, n^2 / sum_ij rho_ij (the sample size an
  /// i.i.d. survey would need for the same variance of the mean).
  std::vector<double> effective_readings;
};

class CorrelatedRegression {
 public:
  /// Precomputes the pair structure of `problem` (O(n^2) per group).
  CorrelatedRegression(RegressionProblem problem, const CorrelatedFitOptions& options);
  ~CorrelatedRegression();

  /// Steps 1-3 on the problem's own y; with bootstrap_resamples > 0 also step 4 (replicate b
  /// draws from Rng(derive_seed(seed, b))).
  CorrelatedFit fit(std::uint64_t seed) const;
  /// Steps 1-3 on other observations at the same rows, without bias correction (throws when a
  /// semivariogram cannot be fitted).
  CorrelatedFit refit(const Eigen::VectorXd& y) const;
  const RegressionProblem& problem() const { return problem_; }

 private:
  struct Pairs;
  Eigen::MatrixXd sandwich(const std::vector<ExponentialVariogram>& models) const;
  CorrelatedFit raw_fit(const Eigen::VectorXd& y) const;  // steps 1-2
  void finish(CorrelatedFit& fit) const;  // step 3
  RegressionProblem problem_;
  CorrelatedFitOptions options_;
  OlsResult design_;  // (X'X)^-1 and A
  std::vector<std::unique_ptr<Pairs>> pairs_;
};

}  // namespace rftaxis::calibrate
