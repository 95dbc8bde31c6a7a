#pragma once
// The spatial structure of residuals: the empirical semivariogram (Matheron 1962) and a fitted
// exponential model with nugget (Gudmundson 1991's correlation plus a white part):
//   gamma(h) = c0 + c1 (1 - exp(-h / a))   for h > 0,   gamma(0) = 0,
// i.e. the covariance C(h) = c1 exp(-h / a) + c0 [h = 0]. In radio terms c1 = sigma^2, the
// shadowing variance; a = d_c, the shadowing correlation distance (correlation 1/e); c0, the
// nugget, is what varies below the survey's resolution: small-scale fading and measurement noise.
// The fit is weighted least squares with Cressie's (1985) weights N(h) / gamma(h)^2, minimised by
// Eigen's Levenberg-Marquardt (unsupported/Eigen/LevenbergMarquardt) over (sqrt c0, sqrt c1, ln a).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::calibrate {

struct SemivariogramOptions {
  double bin_width_m = 0.2;  ///< lag bins [0, w), [w, 2w), ...; pairs at one position fall in the first
  double max_lag_m = 0.0;    ///< last lag used; <= 0: half the largest distance between two readings
  void validate() const;
};

struct SemivariogramBin {
  double lag_m = 0.0;      ///< mean distance of the bin's pairs [m]
  double gamma_db2 = 0.0;  ///< 1/(2 N) sum (r_i - r_j)^2 [dB^2]
  std::uint64_t pairs = 0;
};

/// Bins every pair of rows of one group (pairs across groups are not used) up to the maximum lag;
/// empty bins are left out. O(n^2) in the rows of a group.
std::vector<SemivariogramBin> empirical_semivariogram(const std::vector<Vec3>& position, const Eigen::VectorXd& value,
                                                      const std::vector<std::uint32_t>& group,
                                                      const SemivariogramOptions& options);
/// The largest lag used under `options` for these positions [m].
double effective_max_lag_m(const std::vector<Vec3>& position, const SemivariogramOptions& options);

struct ExponentialVariogram {
  double nugget_db2 = 0.0;        ///< c0
  double partial_sill_db2 = 0.0;  ///< c1 = sigma^2
  double range_m = 1.0;           ///< a = d_c
  double gamma_db2(double lag_m) const;
  double covariance_db2(double lag_m) const;  ///< C(h) for h > 0 (no nugget); c1 at h = 0
  double sigma_db() const;        ///< sqrt(c1): the shadowing sigma
  double nugget_sd_db() const;    ///< sqrt(c0)
};

struct VariogramFit {
  ExponentialVariogram model;
  bool converged = false;
  int lm_status = 0;             ///< Eigen::LevenbergMarquardtSpace::Status
  int evaluations = 0;
  double rms_relative_error = 0.0;  ///< sqrt(sum N (g_hat/g - 1)^2 / sum N) at the fit
  std::string message;
};

/// Fits the exponential model with nugget to the bins (range kept in [min_range_m, 10 x max lag]).
VariogramFit fit_exponential(const std::vector<SemivariogramBin>& bins, double min_range_m = 0.01);

}  // namespace rftaxis::calibrate
