#pragma once
// Gradient from a robust least-squares plane over scattered samples (issue 6, docs/continuous.md):
//   y_j = c + g . (x_j - xbar) + e_j,
// solved by iteratively reweighted least squares with Huber weights (Huber 1964; scale from the
// median absolute deviation, 1.4826 MAD), so the deep nulls of multipath fading do not pull the
// plane. For i.i.d. noise of variance sigma^2 the ordinary LS slope has covariance
//   Cov(g) = sigma^2 (sum_j (x_j - xbar)(x_j - xbar)^T)^{-1}  ~  sigma^2 / (N S^2) I
// for N samples of positional spread S per axis. Knows nothing of radios.
#include <Eigen/Core>
#include <optional>
#include <span>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::optim {

struct PlaneSample {
  VecN position;  ///< where it was taken (any fixed frame, e.g. local odometry; 1 to 3 axes, no heap)
  double value = 0.0;
};

struct PlaneFitOptions {
  int robust_iterations = 3;  ///< IRLS passes after the ordinary LS start (0 = plain LS)
  /// Stop the passes early once one moves the gradient by less than this many of its standard
  /// errors: d = sqrt(dg' G dg) / s, G the gradient block of X'WX and s the scale the pass's
  /// weights used (d bounds the step's Mahalanobis length under the gradient's covariance
  /// s^2 [(X'WX)^-1]_gg from above). 0: always robust_iterations passes. IRLS contracts by a
  /// factor rho ~ 0.2 per pass here, so the gradient then lies within about rho / (1 - rho) tol
  /// standard errors of the converged one (docs/performance.md).
  double step_tolerance_se = 0.0;
  double huber_k = 1.345;     ///< Huber threshold in units of the robust scale (95 % Gaussian efficiency)
  /// Smallest eigenvalue of the position scatter per sample [x-unit^2] below which the geometry
  /// does not determine every gradient component (no excitation in some direction).
  double min_spread2 = 1e-4;
};

struct PlaneFit {
  Eigen::VectorXd gradient;  ///< g
  /// Estimated covariance of g: s^2 (X' W X)^-1 (gradient block), s the robust residual scale.
  Eigen::MatrixXd covariance;
  double intercept = 0.0;    ///< c, the fitted value at the centroid
  Eigen::VectorXd centroid;  ///< xbar
  double residual_scale = 0.0;  ///< robust sigma of the residuals
  double min_spread2 = 0.0;     ///< smallest eigenvalue of the scatter / N
  int samples = 0;
};

/// nullopt when fewer than p + 2 samples or the spread is degenerate.
std::optional<PlaneFit> fit_plane(std::span<const PlaneSample> samples, const PlaneFitOptions& options = {});

// The two steps of Huber IRLS, shared by every robust fit here (also seek::fit_log_distance_peak).
/// The robust residual scale 1.4826 * median |r| (consistent for Gaussian noise); 0 when empty.
double robust_scale(std::span<const double> abs_residuals);
/// Huber weights for residuals |r| and threshold k (in the residuals' units): 1 if |r| <= k, else k / |r|.
void huber_weights(std::span<const double> abs_residuals, double k, std::span<double> weights);

}  // namespace rftaxis::optim
