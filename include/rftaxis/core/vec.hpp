#pragma once
// Positions and displacements. Eigen fixed-size vectors, metres (SI) throughout.
// A 2D world uses Vec3 with z = 0 in the radio module, so one channel type serves both;
// algorithms that work in the world's own dimension use VecN (dynamic size, at most 3, no heap).
#include <Eigen/Core>
#include <cmath>

namespace rftaxis {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Largest spatial dimension a robot moves in.
inline constexpr int kMaxSpatialDim = 3;
/// A spatial vector of the world's dimension (2 or 3); fixed capacity, never allocates.
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxSpatialDim, 1>;

/// Embeds a 2D/3D world vector into 3D (z = 0 for 2D).
inline Vec3 to_vec3(const VecN& v) {
  Vec3 out = Vec3::Zero();
  out.head(v.size()) = v;
  return out;
}
/// The first `dims` coordinates of a 3D position.
inline VecN from_vec3(const Vec3& v, int dims) { return v.head(dims); }
/// v turned by `angle` [rad] about z (the x-y plane); v itself, bit for bit, when angle is 0.
inline Vec3 rotated_xy(const Vec3& v, double angle) {
  if (angle == 0.0) return v;
  const double c = std::cos(angle), s = std::sin(angle);
  return Vec3(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

}  // namespace rftaxis
