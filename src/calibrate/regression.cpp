#include "rftaxis/calibrate/regression.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

std::size_t RegressionProblem::groups() const {
  std::uint32_t g = 0;
  for (const auto v : group) g = std::max(g, v);
  return group.empty() ? 0 : static_cast<std::size_t>(g) + 1;
}

OlsResult ols(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  const Eigen::Index n = X.rows(), p = X.cols();
  if (y.size() != n) throw Error("ols: X has " + std::to_string(n) + " rows, y " + std::to_string(y.size()));
  if (n <= p) throw Error("ols: need more rows (" + std::to_string(n) + ") than parameters (" + std::to_string(p) + ")");
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  OlsResult r;
  r.rank = static_cast<int>(qr.rank());
  if (r.rank < p)
    throw Error("ols: the design has rank " + std::to_string(r.rank) + " < " + std::to_string(p) +
                " parameters (too little spread in distance?)");
  r.beta = qr.solve(y);
  r.residuals = y - X * r.beta;
  // (X'X)^-1 = P R^-1 R^-T P' from the QR factors.
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(p, p).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd inner = Rinv * Rinv.transpose();
  r.xtx_inverse = qr.colsPermutation() * inner * qr.colsPermutation().transpose();
  const double s2 = r.residuals.squaredNorm() / static_cast<double>(n - p);
  r.iid_covariance = s2 * r.xtx_inverse;
  return r;
}

}  // namespace rftaxis::calibrate
