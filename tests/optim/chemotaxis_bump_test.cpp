// Chemotaxis tumbles on contact (issue 12): Chemotaxis::bump draws the new heading uniformly over
// the half circle / half sphere facing away from the obstacle. For a uniform direction u on that
// half, with n the unit contact normal and c = u . n:
//   2D: the angle phi between u and n is uniform on (-pi/2, pi/2): E c = 2/pi, Var c = 1/2 - 4/pi^2,
//       and P(c > cos(pi/4)) = 1/2;
//   3D: c is uniform on (0, 1) (Archimedes' hat-box theorem): E c = 1/2, Var c = 1/12, P(c < 1/2) = 1/2.
// The tangential component has mean 0 by symmetry. Each statistic is checked against its exact
// value within 4 standard errors (computed from the exact variance; ~6e-5 two-sided false alarm
// each), on several normals (axis-aligned, oblique, not of unit length) and seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/chemotaxis.hpp"

namespace rftaxis::optim {
namespace {

constexpr double kPi = std::numbers::pi;

struct Draws {
  double mean_c = 0, mean_tangential = 0, fraction_split = 0;
  double min_c = 1.0, max_norm_error = 0.0;
};

// n draws of bump(normal) from fresh Chemotaxis objects sharing one rng.
Draws draw(int dimension, const Eigen::VectorXd& normal, int n, std::uint64_t seed) {
  ChemotaxisOptions o;
  o.dimension = dimension;
  Rng rng(seed);
  const Eigen::VectorXd unit = normal / normal.norm();
  // A unit tangent (2D: the normal turned by 90 degrees; 3D: any unit vector orthogonal to it).
  Eigen::VectorXd tangent = Eigen::VectorXd::Zero(dimension);
  tangent[0] = -unit[1];
  tangent[1] = unit[0];
  if (tangent.norm() < 1e-9) tangent[0] = 1.0, tangent[1] = 0.0;  // normal along z
  tangent.normalize();
  const double split = dimension == 2 ? std::cos(kPi / 4) : 0.5;
  Draws d;
  for (int i = 0; i < n; ++i) {
    Chemotaxis chemo(o);
    chemo.bump(normal, rng);
    const Eigen::VectorXd& h = chemo.heading();
    const double c = h.dot(unit);
    d.mean_c += c / n;
    d.mean_tangential += h.dot(tangent) / n;
    d.fraction_split += (dimension == 2 ? c > split : c < split) ? 1.0 / n : 0.0;
    d.min_c = std::min(d.min_c, c);
    d.max_norm_error = std::max(d.max_norm_error, std::abs(h.norm() - 1.0));
  }
  return d;
}

void expect_half_sphere(int dimension, const Eigen::VectorXd& normal, std::uint64_t seed) {
  const int n = 20000;
  const Draws d = draw(dimension, normal, n, seed);
  const double mean = dimension == 2 ? 2.0 / kPi : 0.5;
  const double var = dimension == 2 ? 0.5 - 4.0 / (kPi * kPi) : 1.0 / 12.0;
  // The tangential component t: 2D E t^2 = E sin^2 phi = 1/2; 3D E t^2 = (1 - E c^2) / 2 = 1/3.
  const double var_t = dimension == 2 ? 0.5 : 1.0 / 3.0;
  EXPECT_GE(d.min_c, 0.0) << "a heading points into the obstacle";
  EXPECT_LT(d.max_norm_error, 1e-12);
  EXPECT_NEAR(d.mean_c, mean, 4.0 * std::sqrt(var / n)) << "dimension " << dimension << ", seed " << seed;
  EXPECT_NEAR(d.mean_tangential, 0.0, 4.0 * std::sqrt(var_t / n));
  EXPECT_NEAR(d.fraction_split, 0.5, 4.0 * std::sqrt(0.25 / n));
}

TEST(ChemotaxisBump, HeadingsAreUniformOverTheHalfCircleFacingAway) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    expect_half_sphere(2, Eigen::Vector2d(1, 0), seed);
    expect_half_sphere(2, Eigen::Vector2d(-0.6, 0.8), seed);
    expect_half_sphere(2, Eigen::Vector2d(0, -3.0), seed);  // not of unit length: same half circle
  }
}

TEST(ChemotaxisBump, HeadingsAreUniformOverTheHalfSphereFacingAway) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    expect_half_sphere(3, Eigen::Vector3d(0, 0, 1), seed);   // a floor
    expect_half_sphere(3, Eigen::Vector3d(-1, 0, 0), seed);  // a wall
    expect_half_sphere(3, Eigen::Vector3d(1, 2, -2) / 3.0, seed);
  }
}

// A bump is a tumble; the heading it draws is kept by the next move unless the value worsened,
// and a normal of the wrong dimension or zero length is ignored.
TEST(ChemotaxisBump, CountsATumbleAndKeepsTheNewHeading) {
  ChemotaxisOptions o;
  o.run_length = 0.5;
  Chemotaxis c(o);
  Rng rng(7);
  c.next_move(-50.0, rng);
  c.bump(Eigen::Vector2d(0, 1), rng);
  EXPECT_EQ(c.tumbles(), 1);
  const Eigen::VectorXd bumped = c.heading();
  EXPECT_GT(bumped.y(), 0.0);
  const Eigen::VectorXd next = c.next_move(-49.0, rng);  // improved: keeps the bumped heading
  EXPECT_NEAR((next - 0.5 * bumped).norm(), 0.0, 1e-12);
  c.bump(Eigen::Vector2d(0, 0), rng);
  c.bump(Eigen::Vector3d(0, 0, 1), rng);
  EXPECT_EQ(c.tumbles(), 1);
  EXPECT_EQ(c.heading(), bumped);
}

}  // namespace
}  // namespace rftaxis::optim
