#pragma once
// Confidence intervals for regression coefficients fitted to spatially correlated residuals.
// Plain OLS errors assume independent rows; along a survey path neighbouring readings share the
// same shadowing, and a robot passes the same place many times, so the information in n readings
// is that of far fewer. Three methods that know it:
//  - model: the OLS estimate is linear in y, so under the fitted covariance Sigma (exponential with
//    nugget per node, calibrate/semivariogram.hpp; nodes independent) its covariance is exactly
//      Cov(beta_hat) = (X'X)^-1 X' Sigma X (X'X)^-1
//    (the "sandwich"; equivalently the limit of a parametric bootstrap that redraws the residual
//    field). It counts every pair of readings, including a place revisited hours later. Interval:
//    beta_hat +- z_{(1+c)/2} sd. Cost O(n^2 p) per node.
//  - path: moving-block bootstrap along the survey path (Kuensch 1989): blocks are runs of survey
//    stops spanning block_m of path; rows are resampled block by block (all nodes of a stop
//    together) until the resample has n rows, and the regression refitted. Blocks that are far
//    apart on the path but close in space are treated as independent, which they are not.
//  - tiles: spatial block bootstrap (Lahiri 2003, ch. 12): the plane is cut into square tiles of
//    side block_m; tiles are resampled with replacement. Revisits fall in one tile.
// The bootstrap intervals are percentile intervals of `resamples` refits.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rftaxis/calibrate/regression.hpp"
#include "rftaxis/calibrate/semivariogram.hpp"
#include "rftaxis/core/rng.hpp"

namespace rftaxis::calibrate {

enum class IntervalMethod { kModel, kPathBlocks, kTiles };
std::string to_string(IntervalMethod m);

struct Interval {
  double lo = 0.0, hi = 0.0;
  bool contains(double v) const { return lo <= v && v <= hi; }
  double width() const { return hi - lo; }
};

/// (X'X)^-1 X' Sigma X (X'X)^-1, Sigma block-diagonal by group with variograms[group].
Eigen::MatrixXd model_covariance(const RegressionProblem& problem, const OlsResult& fit,
                                 const std::vector<ExponentialVariogram>& variograms);

/// Normal intervals beta_hat +- z sd from a covariance.
std::vector<Interval> normal_intervals(const Eigen::VectorXd& beta, const Eigen::MatrixXd& covariance, double confidence);

struct BootstrapOptions {
  IntervalMethod method = IntervalMethod::kPathBlocks;  ///< kPathBlocks or kTiles
  double block_m = 5.0;      ///< path length of a block, or a tile's side [m]
  int resamples = 1000;
  double confidence = 0.95;
  void validate() const;
};

struct BootstrapResult {
  Eigen::MatrixXd samples;  ///< resamples x p refitted coefficients (rank-deficient resamples skipped)
  std::vector<Interval> intervals;  ///< percentile intervals
  Eigen::VectorXd sd;       ///< bootstrap standard deviations
  std::size_t blocks = 0;   ///< blocks available (path: distinct block starts; tiles: non-empty tiles)
  int skipped = 0;          ///< resamples whose design was singular
};

BootstrapResult block_bootstrap(const RegressionProblem& problem, const BootstrapOptions& options, Rng& rng);

/// The q-quantile of the standard normal (Acklam's rational approximation refined by one Halley
/// step; |error| < 1e-12).
double normal_quantile(double q);
/// Sample quantile, type 7 (linear interpolation), of unsorted values.
double quantile(std::vector<double> values, double q);

}  // namespace rftaxis::calibrate
