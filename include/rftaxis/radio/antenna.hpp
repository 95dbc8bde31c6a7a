#pragma once
// A node antenna's elevation pattern. A node mounted above the receiver's plane, with an antenna whose
// gain falls towards its nadir (a vertical dipole or a wall-mounted anchor), is heard best not beneath
// it but on a ring around it (docs/calibrate.md, "Where is the maximum?"; docs/models.md, "Antenna").
//   G(psi) = cos^q(psi)  in power,   gain_db = 10 q log10(cos psi),   cos psi = d_h / d,
// psi the elevation of the receiver seen from the node (0 at the horizon), d_h and d the horizontal
// and 3-D distances, d_h clamped below at kMinHorizontalDistance_m (the null itself is never reached:
// no real antenna has a perfect one). q = 0 is isotropic (gain 0 dB everywhere); a vertical half-wave
// dipole is close to q = 2-3 within 60 degrees of the horizon. The pattern is symmetric about the
// vertical and the same above and below the horizon. `rftaxis calibrate` fits q per node
// (calibrate/maximum.hpp) with the same formula, so a fitted q means the same thing here.
//
// With a log-distance law of exponent n and the node a height h above the receiver's plane, the
// received power in that plane peaks at d_h* = h sqrt(q / n) (set the derivative in u = d_h^2 of
// 5 q log10 u - 5 (n + q) log10(u + h^2) to zero).
#include "rftaxis/core/vec.hpp"

namespace rftaxis::radio {

struct ElevationPattern {
  /// Below this horizontal distance cos psi is taken at it [m] (the nadir null is not infinitely deep).
  static constexpr double kMinHorizontalDistance_m = 0.05;

  double exponent = 0.0;  ///< q >= 0: 0 isotropic.

  bool isotropic() const { return exponent == 0.0; }
  /// 10 q log10(cos psi) [dB] at `offset` = receiver - antenna (3-D); 0 for an isotropic antenna.
  double gain_db(const Vec3& offset) const;
  /// The ring radius h sqrt(q / n) where the received power peaks in a plane h below (or above) the
  /// antenna, for a log-distance exponent n > 0.
  double peak_horizontal_distance_m(double height_m, double path_loss_exponent) const;
  void validate() const;  ///< Throws rftaxis::Error if q is negative or not finite.
};

}  // namespace rftaxis::radio
