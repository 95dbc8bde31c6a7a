#include "rftaxis/optim/plane_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace rftaxis::optim {

double robust_scale(std::span<const double> abs_residuals) {
  if (abs_residuals.empty()) return 0.0;
  std::vector<double> r(abs_residuals.begin(), abs_residuals.end());
  const auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
  std::nth_element(r.begin(), mid, r.end());
  return 1.4826 * *mid;
}

void huber_weights(std::span<const double> abs_residuals, double k, std::span<double> weights) {
  for (std::size_t j = 0; j < abs_residuals.size(); ++j)
    weights[j] = abs_residuals[j] <= k ? 1.0 : k / abs_residuals[j];
}

std::optional<PlaneFit> fit_plane(std::span<const PlaneSample> samples, const PlaneFitOptions& options) {
  if (samples.empty()) return std::nullopt;
  const auto p = samples.front().position.size();
  const auto n = static_cast<Eigen::Index>(samples.size());
  if (n < p + 2) return std::nullopt;
  Eigen::VectorXd centroid = Eigen::VectorXd::Zero(p);
  for (const auto& s : samples) centroid += s.position;
  centroid /= static_cast<double>(n);
  Eigen::MatrixXd design(n, p + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    design(j, 0) = 1.0;
    design.row(j).tail(p) = (samples[static_cast<std::size_t>(j)].position - centroid).transpose();
    y(j) = samples[static_cast<std::size_t>(j)].value;
  }
  const Eigen::MatrixXd scatter = design.rightCols(p).transpose() * design.rightCols(p) / static_cast<double>(n);
  const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scatter).eigenvalues().minCoeff();
  if (!(min_eig > options.min_spread2)) return std::nullopt;

  Eigen::VectorXd w = Eigen::VectorXd::Ones(n), beta = Eigen::VectorXd::Zero(p + 1), abs_r(n);
  Eigen::MatrixXd normal(p + 1, p + 1);
  double scale = 0.0;
  for (int it = 0; it <= options.robust_iterations; ++it) {
    const Eigen::MatrixXd wd = w.asDiagonal() * design;
    normal = design.transpose() * wd;
    const Eigen::VectorXd before = beta;
    beta = normal.ldlt().solve(wd.transpose() * y);
    const Eigen::VectorXd dg = (beta - before).tail(p);
    const bool converged = it > 1 && options.step_tolerance_se > 0.0 &&
                           std::sqrt(dg.dot(normal.bottomRightCorner(p, p) * dg)) < options.step_tolerance_se * scale;
    abs_r = (y - design * beta).cwiseAbs();
    const std::span<const double> r(abs_r.data(), static_cast<std::size_t>(n));
    scale = robust_scale(r);
    if (it == options.robust_iterations || converged || scale <= 0.0) break;
    huber_weights(r, options.huber_k * scale, std::span<double>(w.data(), static_cast<std::size_t>(n)));
  }
  if (!beta.allFinite()) return std::nullopt;
  PlaneFit fit;
  fit.gradient = beta.tail(p);
  const Eigen::MatrixXd inverse = normal.ldlt().solve(Eigen::MatrixXd::Identity(p + 1, p + 1));
  fit.covariance = scale * scale * inverse.bottomRightCorner(p, p);
  fit.intercept = beta(0);
  fit.centroid = centroid;
  fit.residual_scale = scale;
  fit.min_spread2 = min_eig;
  fit.samples = static_cast<int>(n);
  return fit;
}

}  // namespace rftaxis::optim
