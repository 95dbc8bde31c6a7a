// Recovery: on surveys drawn from the belief's own law (log-distance, no walls, the node in the robot's
// plane, Gaussian noise), the posterior mean's error shrinks as the path grows at the rate the Fisher
// information predicts. For the node's position and the nuisance (P0, n), the Cramer-Rao bound of a
// path is [J^-1]_xy with J = sum_i g_i g_i^T / sigma^2,
//   g = d mu / d(x_n, y_n, P0, n) = (-(10 n / ln 10) (x_n - p) / d^2, 1, -10 log10 d).
// The priors are wide (their information is < 1 % of the data's). The bound is an asymptotic one: it holds
// where the errors are small against the distances (at 2 dB and a reading every 0.5 m the 32 m square's
// RMSE is 1.4 times its bound, at 1 dB 1.2 times: the law's curvature), so the survey is in that regime:
// 1 dB, a reading every 0.25 m. The posterior mean lives on a 0.05 m grid: where the posterior is
// narrower than a cell it rounds to a cell centre, adding at most res^2 / 12 per axis: the expected
// RMSE is sqrt(tr CRLB + res^2 / 6) at most, and sqrt(tr CRLB) at least.
// Tolerance: the squared error of a 2-D Gaussian error has relative sd 1, so an RMSE from M replicates
// has relative standard error 1/(2 sqrt M) (7.9 % at M = 40); a ratio of two, sqrt 2 times that.
// We allow 3.5 standard errors (both the ratio and each RMSE against its bound).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/locate/belief.hpp"

namespace rftaxis::locate {
namespace {

constexpr double kP0 = -40.0, kN = 2.5, kSigma = 1.0;

std::vector<Vec3> loop_path(double spacing_m) {
  // Outer square (1,1)-(9,9), then an inner one (3,3)-(7,7): 48 m.
  const std::vector<Vec2> corners = {{1, 1}, {9, 1}, {9, 9}, {1, 9}, {1, 1}, {3, 3}, {7, 3}, {7, 7}, {3, 7}, {3, 3}};
  std::vector<Vec3> pts;
  for (std::size_t k = 0; k + 1 < corners.size(); ++k) {
    const Vec2 a = corners[k], b = corners[k + 1];
    const int steps = static_cast<int>(std::round((b - a).norm() / spacing_m));
    for (int i = 0; i < steps; ++i) {
      const Vec2 p = a + (b - a) * (static_cast<double>(i) / steps);
      pts.emplace_back(p.x(), p.y(), 0.0);
    }
  }
  return pts;
}

double crlb_trace(const std::vector<Vec3>& path, const Vec2& node) {
  Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
  for (const Vec3& p : path) {
    const Vec2 r = node - p.head<2>();
    const double d2 = r.squaredNorm();
    Eigen::Vector4d g;
    g << -(10.0 * kN / std::numbers::ln10) * r / d2, 1.0, -10.0 * std::log10(std::sqrt(d2));
    j += g * g.transpose() / (kSigma * kSigma);
  }
  const Eigen::Matrix4d c = j.inverse();
  return c(0, 0) + c(1, 1);
}

TEST(LocateRecovery, ErrorShrinksWithThePathAtTheFisherRate) {
  world::GridGeometry grid;
  grid.origin_m = Vec2(0, 0);
  grid.resolution_m = 0.05;
  grid.width = 200, grid.height = 200;
  LocateOptions options;
  options.heights_m = {0.0};
  options.bin_m = 0.0;  // independent readings: one observation each, at full weight
  options.weight = 1.0;
  options.prior.p0_dbm = {-40.0, 40.0};
  options.prior.exponent = {2.5, 4.0};
  options.prior.noise_sd_db = kSigma;
  options.prior.noise_dof = 1.0;
  const Vec2 node(6.3, 4.7);
  const std::vector<Vec3> full = loop_path(0.25);
  const std::vector<Vec3> part(full.begin(), full.begin() + 128);  // the first 32 m: the outer square
  const double bound_part = std::sqrt(crlb_trace(part, node)), bound_full = std::sqrt(crlb_trace(full, node));
  ASSERT_GT(bound_part / bound_full, 1.5);  // the test has something to see
  const double rounding = grid.resolution_m * grid.resolution_m / 6.0;

  constexpr int kReplicates = 40;
  double se_part = 0.0, se_full = 0.0;
  Rng rng(424242);
  for (int m = 0; m < kReplicates; ++m) {
    Belief belief(grid, {}, 0.0, options);
    for (std::size_t i = 0; i < full.size(); ++i) {
      const double d = (full[i].head<2>() - node).norm();
      Bin b;
      b.position = full[i];
      b.rssi_dbm = kP0 - 10.0 * kN * std::log10(d) + kSigma * rng.normal();
      belief.add(b);
      if (i + 1 == part.size()) se_part += (belief.posterior().mean_m().head<2>() - node).squaredNorm();
    }
    se_full += (belief.posterior().mean_m().head<2>() - node).squaredNorm();
  }
  const double rmse_part = std::sqrt(se_part / kReplicates), rmse_full = std::sqrt(se_full / kReplicates);
  const double rel_se = 1.0 / (2.0 * std::sqrt(static_cast<double>(kReplicates)));
  EXPECT_LT(rmse_full, rmse_part);
  // Each RMSE between its bound and the bound with rounding, widened by 3.5 standard errors; the ratio
  // within the range those allow.
  const double hi_part = std::sqrt(bound_part * bound_part + rounding),
               hi_full = std::sqrt(bound_full * bound_full + rounding);
  EXPECT_GT(rmse_part, bound_part * (1.0 - 3.5 * rel_se));
  EXPECT_LT(rmse_part, hi_part * (1.0 + 3.5 * rel_se));
  EXPECT_GT(rmse_full, bound_full * (1.0 - 3.5 * rel_se));
  EXPECT_LT(rmse_full, hi_full * (1.0 + 3.5 * rel_se));
  const double ratio_se = 3.5 * std::sqrt(2.0) * rel_se;
  EXPECT_GT(rmse_part / rmse_full, bound_part / hi_full * (1.0 - ratio_se));
  EXPECT_LT(rmse_part / rmse_full, hi_part / bound_full * (1.0 + ratio_se));
}

}  // namespace
}  // namespace rftaxis::locate
