#pragma once
// Synthetic surveys from known parameters, for the calibration tests: a robot-like path (a
// persistent random walk in a room, reflected at its walls, with stops where it takes several
// readings), and for each node the log-distance law plus exact Gudmundson shadowing (the cosine
// sum of radio::CorrelatedShadowing without band limit) plus i.i.d. Gaussian nugget per reading.
#include <Eigen/Cholesky>
#include <cmath>
#include <string>
#include <vector>

#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/radio/shadowing.hpp"

namespace rftaxis::calibrate::testing {

struct PathSpec {
  Vec2 lo = Vec2(0, 0), hi = Vec2(9, 7);
  double length_m = 120.0;
  double step_m = 0.1;              ///< distance between survey stops
  double heading_sd = 0.6;          ///< heading diffusion [rad / sqrt(m)]
  int readings_per_stop = 1;
  double height_m = 1.3;
};

/// Stops along a persistent random walk.
inline std::vector<Vec3> robot_path(const PathSpec& spec, Rng& rng) {
  std::vector<Vec3> stops;
  Vec2 p = spec.lo + Vec2(rng.uniform(), rng.uniform()).cwiseProduct(spec.hi - spec.lo);
  double heading = rng.uniform(0.0, 2.0 * M_PI);
  const auto count = static_cast<int>(spec.length_m / spec.step_m);
  for (int k = 0; k < count; ++k) {
    stops.emplace_back(p.x(), p.y(), spec.height_m);
    heading += spec.heading_sd * std::sqrt(spec.step_m) * rng.normal();
    Vec2 next = p + spec.step_m * Vec2(std::cos(heading), std::sin(heading));
    for (int axis = 0; axis < 2; ++axis) {  // reflect at the walls
      if (next[axis] < spec.lo[axis] || next[axis] > spec.hi[axis]) {
        next[axis] = std::clamp(2.0 * (next[axis] < spec.lo[axis] ? spec.lo[axis] : spec.hi[axis]) - next[axis],
                                spec.lo[axis], spec.hi[axis]);
        heading = axis == 0 ? M_PI - heading : -heading;
      }
    }
    p = next;
  }
  return stops;
}

/// An exact draw of the zero-mean Gaussian field with covariance sigma^2 exp(-|x - x'| / d_c) at
/// the given sites (Cholesky factor of the covariance matrix times i.i.d. normals). Sites must be
/// distinct.
inline Eigen::VectorXd gp_draw(const std::vector<Vec3>& sites, double sigma_db, double correlation_m, Rng& rng) {
  const auto n = static_cast<Eigen::Index>(sites.size());
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      K(i, j) = K(j, i) = sigma_db * sigma_db *
                          std::exp(-(sites[static_cast<std::size_t>(i)] - sites[static_cast<std::size_t>(j)]).norm() / correlation_m);
  K.diagonal().array() += 1e-9 * sigma_db * sigma_db;
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = rng.normal();
  return llt.matrixL() * z;
}

struct Truth {
  double p0_dbm = -50.0, exponent = 2.2, sigma_db = 4.0, correlation_m = 1.5, nugget_sd_db = 3.0;
};

/// One survey: every node heard at every stop (readings_per_stop readings there).
inline Survey synthetic_survey(const std::vector<Vec3>& stops, const std::vector<Vec3>& nodes, const Truth& t,
                               int readings_per_stop, Rng& rng) {
  std::vector<RawReading> rows;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < nodes.size(); ++i) names.push_back("n" + std::to_string(i));
  std::vector<Eigen::VectorXd> shadowing;
  for (std::size_t i = 0; i < nodes.size(); ++i) shadowing.push_back(gp_draw(stops, t.sigma_db, t.correlation_m, rng));
  double time = 0.0;
  for (std::size_t s = 0; s < stops.size(); ++s) {
    const Vec3& x = stops[s];
    for (int r = 0; r < readings_per_stop; ++r, time += 0.3)
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const double d = std::max(0.1, (x - nodes[i]).norm());
        const double rssi = t.p0_dbm - 10.0 * t.exponent * std::log10(d) + shadowing[i][static_cast<Eigen::Index>(s)] +
                            t.nugget_sd_db * rng.normal();
        rows.push_back({x, static_cast<std::uint32_t>(i), rssi, time, 0});
      }
  }
  return make_survey(rows, true, names, nodes, "<synthetic>");
}

}  // namespace rftaxis::calibrate::testing
