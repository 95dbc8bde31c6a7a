// The belief's closed-form marginalisation against brute-force numerical integration: on a tiny grid with
// a wall, for every (cell, height) hypothesis, the evidence
//   p(y | c, h) = int int N(y | X theta, sigma^2 I) N(theta | m0, sigma^2 V0) IG(sigma^2 | a0, b0) dtheta dsigma^2
// computed by a 4-D trapezoid over theta (on a whitened grid around the conditional mode, spacing 1 sd, +-6 sd:
// the trapezoid error on a Gaussian is ~2 exp(-2 pi^2) ~ 5e-9 per axis) inside a trapezoid over
// log sigma^2 (smooth, decaying at both ends), with the regressors computed from the geometry directly
// (3-D distance, horizontal distance, walls by radio::crosses) in the original basis (P0, n, L_w, q).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/locate/belief.hpp"
#include "rftaxis/radio/walls.hpp"

namespace rftaxis::locate {
namespace {

struct Obs {
  Eigen::Vector4d x;
  double y;
};

// log of the brute-force evidence of the observations under the prior.
double brute_force_log_evidence(const std::vector<Obs>& obs, const RadioPrior& prior, double weight) {
  const Eigen::Vector4d m0 = prior.mean();
  const double s0sq = prior.noise_sd_db * prior.noise_sd_db;
  const Eigen::Matrix4d v0 = prior.sd().cwiseAbs2().asDiagonal() * (1.0 / s0sq);
  const Eigen::Matrix4d v0_inv = v0.inverse();
  const double log_det_v0 = std::log(v0.determinant());
  const double a0 = 0.5 * prior.noise_dof, b0 = 0.5 * prior.noise_dof * s0sq;
  // Placement of the theta grid: the conditional posterior's mode and shape (independent of sigma^2 up
  // to the scale sigma), by ordinary normal equations in this basis.
  Eigen::Matrix4d lambda = v0_inv;
  Eigen::Vector4d rhs = v0_inv * m0;
  for (const Obs& o : obs) lambda += weight * o.x * o.x.transpose(), rhs += weight * o.x * o.y;
  const Eigen::Vector4d mode = lambda.ldlt().solve(rhs);
  const Eigen::Matrix4d shape = Eigen::Matrix4d(lambda.inverse()).llt().matrixL();  // theta = mode + sigma shape z
  const double log_det_shape = std::log(shape.determinant());
  // Where log sigma^2 matters: around the residual scale at the mode.
  double rss = (mode - m0).dot(v0_inv * (mode - m0));
  for (const Obs& o : obs) rss += weight * (o.y - o.x.dot(mode)) * (o.y - o.x.dot(mode));
  const double v_centre = std::log((2.0 * b0 + rss) / (2.0 * a0 + weight * static_cast<double>(obs.size())));
  const double n = weight * static_cast<double>(obs.size());  // the tempered likelihood: each reading to the power w

  constexpr int kZ = 6;  // z in [-kZ h, kZ h] on each axis
  constexpr double kH = 1.0;
  // log sigma^2 from v_centre - 5 to v_centre + 16: the left tail falls as exp(-b / sigma^2), the right one
  // only as sigma^(-2 a_n) = exp(-a_n v) (a_n = 3 here: e^-48 at the end).
  constexpr int kVLow = 100, kVHigh = 320;
  constexpr double kDv = 0.05;
  std::vector<double> zs;
  for (int i = -kZ; i <= kZ; ++i) zs.push_back(i * kH);
  double total = 0.0;
  double scale = 0.0;  // log of a common factor, to keep the sum in range
  bool first = true;
  std::vector<double> terms;
  terms.reserve(kVLow + kVHigh + 1);
  for (int iv = -kVLow; iv <= kVHigh; ++iv) {
    const double v = v_centre + iv * kDv, var = std::exp(v), sigma = std::sqrt(var);
    // IG(sigma^2 | a0, b0) d sigma^2 = exp(v) dv
    const double log_ig = a0 * std::log(b0) - std::lgamma(a0) - (a0 + 1.0) * v - b0 / var + v;
    double inner = 0.0;
    Eigen::Vector4d z;
    // Q at the mode (z = 0), taken out of the exponent so nothing underflows.
    double q_min = (mode - m0).dot(v0_inv * (mode - m0));
    for (const Obs& o : obs) q_min += weight * (o.y - o.x.dot(mode)) * (o.y - o.x.dot(mode));
    for (double z0 : zs)
      for (double z1 : zs)
        for (double z2 : zs)
          for (double z3 : zs) {
            z << z0, z1, z2, z3;
            const Eigen::Vector4d theta = mode + sigma * (shape * z);
            double q = 0.0;
            for (const Obs& o : obs) q += weight * (o.y - o.x.dot(theta)) * (o.y - o.x.dot(theta));
            const Eigen::Vector4d dt = theta - m0;
            const double qp = dt.dot(v0_inv * dt);
            inner += std::exp(-0.5 * (q + qp - q_min) / var);
          }
    // dtheta = sigma^4 |shape| h^4 dz;  N(theta | m0, sigma^2 V0) has normaliser (2 pi sigma^2)^-2 |V0|^-1/2.
    const double log_term = std::log(inner) - 0.5 * q_min / var + 4.0 * std::log(sigma) + log_det_shape +
                            4.0 * std::log(kH) - 0.5 * n * std::log(2.0 * std::numbers::pi * var) -
                            0.5 * 4 * std::log(2.0 * std::numbers::pi * var) - 0.5 * log_det_v0 + log_ig +
                            std::log(kDv);
    terms.push_back(log_term);
    if (first || log_term > scale) scale = log_term, first = false;
  }
  for (double t : terms) total += std::exp(t - scale);
  return scale + std::log(total);
}

// weight 1: the plain likelihood; below, the one tempered by w (LocateOptions::weight),
// prod_i N(y_i | x_i theta, sigma^2)^w, integrated the same way.
void check_exactness(double fixed_weight, double correlation_m, bool snapped = false) {
  world::GridGeometry grid;
  grid.origin_m = Vec2(1.0, 1.0);
  grid.resolution_m = 0.5;
  grid.width = 2, grid.height = 2;
  const std::vector<WallSegment> walls = {{Vec2(0.0, 2.05), Vec2(4.0, 1.95), 2}};
  LocateOptions options;
  options.heights_m = {0.0, 1.2};
  options.prior.noise_dof = 5.0;
  options.weight = fixed_weight;
  options.correlation_m = correlation_m;
  options.snap_receivers = snapped;
  const double reference_z = 0.3;
  Belief belief(grid, walls, reference_z, options);
  Rng rng(11);
  std::vector<Bin> bins;
  std::vector<Vec3> walls_from;
  for (int i = 0; i < 6; ++i) {
    Bin b;
    b.position =
        Vec3(-1.0 + 5.0 * rng.uniform(), -1.0 + 5.0 * rng.uniform(), reference_z + 0.2 * (rng.uniform() - 0.5));
    if (snapped && i % 2 == 0) {
      // In the grid and in the antenna plane: the belief takes it at its cell's centre, and so does the
      // brute force below.
      b.position = Vec3(1.0 + 1.0 * rng.uniform(), 1.0 + 1.0 * rng.uniform(), reference_z);
    }
    b.rssi_dbm = -55.0 + 10.0 * rng.uniform();
    belief.add(b);
    walls_from.push_back(b.position);  // the wall counts are from where the receiver was
    const world::CellIndex c = grid.cell_of(b.position.head<2>());
    if (snapped && grid.contains(c) && b.position.z() == reference_z) b.position.head<2>() = grid.centre_of(c);
    bins.push_back(b);
  }
  const Posterior post = belief.posterior();
  // w: the fixed one, or N / sum_ij exp(-d_ij / d_c) by its definition (the design effect).
  double sum = 0.0;
  for (const Bin& a : bins)
    for (const Bin& b : bins) sum += std::exp(-(a.position - b.position).head<2>().norm() / correlation_m);
  const double weight = fixed_weight > 0.0 ? fixed_weight : static_cast<double>(bins.size()) / sum;
  EXPECT_NEAR(post.evidence_weight, weight, 1e-12);
  std::vector<double> brute(post.log_evidence.size());
  radio::Wall wall;
  wall.from = walls[0].from, wall.to = walls[0].to;
  for (std::size_t h = 0; h < options.heights_m.size(); ++h)
    for (int iy = 0; iy < grid.height; ++iy)
      for (int ix = 0; ix < grid.width; ++ix) {
        const Vec2 c = grid.centre_of({ix, iy});
        const Vec3 node(c.x(), c.y(), reference_z + options.heights_m[h]);
        std::vector<Obs> obs;
        for (std::size_t i = 0; i < bins.size(); ++i) {
          const Bin& b = bins[i];
          const double d = std::max((node - b.position).norm(), options.min_distance_m);
          const double dh = std::max((node - b.position).head<2>().norm(), options.min_distance_m);
          const double w = radio::crosses(wall, walls_from[i], Vec3(node.x(), node.y(), walls_from[i].z())) ? 1.0 : 0.0;
          Obs o;
          o.x << 1.0, -10.0 * std::log10(d), -w, 10.0 * std::log10(dh / d);
          o.y = b.rssi_dbm;
          obs.push_back(o);
        }
        brute[h * grid.size() + grid.linear({ix, iy})] = brute_force_log_evidence(obs, options.prior, weight);
      }
  double top = -1e300;
  for (double v : brute) top = std::max(top, v);
  double total = 0.0;
  for (double v : brute) total += std::exp(v - top);
  for (std::size_t k = 0; k < brute.size(); ++k) {
    EXPECT_NEAR(post.log_evidence[k], brute[k], 1e-6) << "hypothesis " << k;
    EXPECT_NEAR(post.probability[k], std::exp(brute[k] - top) / total, 1e-6) << "hypothesis " << k;
  }
  // Not all hypotheses alike (the test would pass trivially if the evidence ignored the geometry).
  EXPECT_GT(*std::max_element(post.probability.begin(), post.probability.end()),
            1.1 * *std::min_element(post.probability.begin(), post.probability.end()));
}

TEST(LocateExactness, EvidenceEqualsBruteForceIntegrationOverTheLawAndTheNoise) { check_exactness(1.0, 3.0); }
TEST(LocateExactness, TemperedEvidenceEqualsBruteForceIntegration) { check_exactness(0.25, 3.0); }
TEST(LocateExactness, DesignEffectWeightedEvidenceEqualsBruteForceIntegration) { check_exactness(0.0, 1.5); }
TEST(LocateExactness, SnappedReceiversEqualBruteForceIntegrationAtTheirCellCentres) { check_exactness(0.0, 1.5, true); }

}  // namespace
}  // namespace rftaxis::locate
