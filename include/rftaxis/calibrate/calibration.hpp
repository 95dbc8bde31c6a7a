#pragma once
// `rftaxis calibrate` as a library call: the log-distance law per node and pooled (one exponent),
// each with the semivariogram of its residuals and an exponential model with nugget, intervals that
// respect the spatial correlation, and the residual distribution (docs/calibrate.md).
//
// Intervals, for every parameter (P0 [dBm] at d0, exponent n):
//   interval     the parametric bootstrap-t under the fitted covariance (calibrate/correlated_fit.hpp):
//                the one to read; coverage checked on synthetic surveys (tests/calibrate)
//   normal       beta_hat +- z sd with the sandwich covariance (too narrow when theta is uncertain)
//   path_blocks  moving-block bootstrap along the survey path (too narrow where the path revisits)
//   ols_iid      plain OLS (independent readings): far too narrow, shown to say how far
#include <cstdint>
#include <string>
#include <vector>

#include "rftaxis/calibrate/correlated_fit.hpp"
#include "rftaxis/calibrate/intervals.hpp"
#include "rftaxis/calibrate/law_fit.hpp"
#include "rftaxis/calibrate/residual_stats.hpp"
#include "rftaxis/calibrate/semivariogram.hpp"
#include "rftaxis/calibrate/survey.hpp"

namespace rftaxis::calibrate {

struct CalibrationOptions {
  LawOptions law;
  SemivariogramOptions semivariogram;
  double confidence = 0.95;
  int bootstrap_resamples = 200;  ///< B of the bootstrap-t (>= 50; 0: interval = normal)
  int block_resamples = 1000;     ///< resamples of the path-block bootstrap
  /// Block length of the path-block bootstrap [m of path]; <= 0: 10 fitted d_c, within [1 m, path / 10].
  double block_m = 0.0;
  std::uint64_t seed = 1;
  int threads = 1;
  void validate() const;
};

struct Estimate {
  double value = 0.0;
  Interval interval;     ///< bootstrap-t
  Interval normal;       ///< sandwich, normal
  Interval path_blocks;  ///< path-block bootstrap
  Interval ols_iid;      ///< independent-errors OLS
};

/// The spatial part of a fit: semivariogram, model, and how much independent information there is.
struct SpatialSummary {
  std::vector<SemivariogramBin> semivariogram;
  VariogramFit variogram;      ///< the fit to the semivariogram
  ExponentialVariogram model;  ///< = variogram.model
  double effective_readings = 0.0;
  ResidualStats residuals;
};

struct NodeCalibration {
  std::string name;
  Vec3 position = Vec3::Zero();
  std::size_t readings = 0, sites = 0;
  double min_distance_m = 0.0, max_distance_m = 0.0;  ///< of the readings (3-D, unclamped)
  Estimate p0_dbm, exponent;
  SpatialSummary spatial;
  double block_m = 0.0;  ///< of the path-block bootstrap
  std::size_t blocks = 0;
  int bootstrap_used = 0;        ///< bootstrap-t replicates kept (refitted)
  int bootstrap_resamples = 0;   ///< drawn
  std::string bootstrap_draws;   ///< "cholesky" (exact) or "spectral" (approximate; above 3000 sites)
  std::vector<double> residuals_db;  ///< per reading, in the node's reading order
  Law law(const LawOptions& options) const;
};

struct PooledCalibration {
  Estimate exponent;
  std::vector<Estimate> p0_dbm;        ///< per node (survey order)
  std::vector<SpatialSummary> nodes;   ///< per node, on the pooled fit's residuals
  /// One semivariogram over every node's pairs (pairs within a node; pooled over nodes): the
  /// shadowing and nugget of the radio block.
  SpatialSummary pooled;
  double block_m = 0.0;
  int bootstrap_used = 0;
  int bootstrap_resamples = 0;
  std::vector<std::string> bootstrap_draws;  ///< per node (survey order)
};

struct Calibration {
  std::string source;
  std::size_t readings = 0, stops = 0;
  double path_length_m = 0.0;
  CalibrationOptions options;
  std::vector<NodeCalibration> nodes;
  PooledCalibration pooled;
};

/// Throws rftaxis::Error when a fit is impossible (too few readings, no spread in distance).
Calibration calibrate(const Survey& survey, const CalibrationOptions& options);

}  // namespace rftaxis::calibrate
