#pragma once
// A linear regression y = X beta + e over survey readings, with what the interval methods need to
// know about each row: where it was measured, which node's field it samples (group) and where on
// the survey path it lies. Solved by Eigen's column-pivoting Householder QR (rank-revealing).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::calibrate {

struct RegressionProblem {
  Eigen::MatrixXd X;                 ///< n x p design
  Eigen::VectorXd y;                 ///< n observations [dB]
  std::vector<Vec3> position;        ///< n measurement positions [m]
  std::vector<std::uint32_t> group;  ///< n: the node whose field the row samples (residual fields of
                                     ///< different groups are taken as independent)
  std::vector<std::uint64_t> stop;   ///< n: survey stop (path order)
  std::vector<double> path_m;        ///< n: path distance at that stop [m]
  std::size_t rows() const { return static_cast<std::size_t>(y.size()); }
  std::size_t groups() const;        ///< 1 + the largest group index
};

struct OlsResult {
  Eigen::VectorXd beta;       ///< p estimates
  Eigen::VectorXd residuals;  ///< n: y - X beta
  Eigen::MatrixXd xtx_inverse;  ///< (X'X)^-1, p x p
  /// The textbook OLS covariance s^2 (X'X)^-1, s^2 = RSS / (n - p): right for independent errors
  /// only; on spatially correlated residuals it is far too small (reported for comparison).
  Eigen::MatrixXd iid_covariance;
  int rank = 0;
};

/// Least squares by ColPivHouseholderQR. Throws rftaxis::Error when X has not full column rank
/// (e.g. every reading at one distance).
OlsResult ols(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

}  // namespace rftaxis::calibrate
