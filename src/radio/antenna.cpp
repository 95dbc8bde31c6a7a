#include "rftaxis/radio/antenna.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::radio {

double ElevationPattern::gain_db(const Vec3& offset) const {
  if (isotropic()) return 0.0;
  const double horizontal = std::max(offset.head<2>().norm(), kMinHorizontalDistance_m);
  const double distance = std::hypot(horizontal, offset.z());
  return 10.0 * exponent * std::log10(horizontal / distance);
}

double ElevationPattern::peak_horizontal_distance_m(double height_m, double path_loss_exponent) const {
  if (exponent <= 0.0 || path_loss_exponent <= 0.0) return 0.0;
  return std::abs(height_m) * std::sqrt(exponent / path_loss_exponent);
}

void ElevationPattern::validate() const {
  if (!(std::isfinite(exponent) && exponent >= 0.0))
    throw Error("elevation_exponent: must be finite and >= 0 (0: isotropic), got " + std::to_string(exponent));
}

}  // namespace rftaxis::radio
