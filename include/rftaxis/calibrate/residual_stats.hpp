#pragma once
// Is a residual distribution Gaussian in dB? Moments, quantiles and two normality statistics:
//  - Jarque-Bera, JB = n/6 (g1^2 + g2^2 / 4) (g1 skewness, g2 excess kurtosis): chi^2_2 under
//    i.i.d. Gaussian data (5 % critical value 5.99);
//  - Anderson-Darling A^2 against the normal with the sample's mean and sd, with Stephens' (1974)
//    small-sample factor A*^2 = A^2 (1 + 0.75/n + 2.25/n^2) (5 % critical value 0.752).
// Both null distributions assume independent readings: on spatially correlated residuals the
// statistics grow with n faster than under the null, so read them as descriptions of the shape
// (g1, g2 and the quantiles say how it departs), not as p-values.
#include <cstddef>
#include <vector>

namespace rftaxis::calibrate {

struct ResidualStats {
  std::size_t count = 0;
  double mean_db = 0, sd_db = 0;
  double skewness = 0;         ///< g1 = m3 / m2^1.5
  double excess_kurtosis = 0;  ///< g2 = m4 / m2^2 - 3
  double jarque_bera = 0;
  double anderson_darling = 0;  ///< A*^2
  double p01_db = 0, p05_db = 0, p50_db = 0, p95_db = 0, p99_db = 0;
  double mad_sd_db = 0;  ///< 1.4826 x median absolute deviation: a robust sd
};

/// Needs at least 8 values (throws rftaxis::Error).
ResidualStats residual_stats(const std::vector<double>& residuals_db);

}  // namespace rftaxis::calibrate
