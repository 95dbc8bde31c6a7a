#include "rftaxis/radio/path_loss.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/units.hpp"

namespace rftaxis::radio {
namespace {
void require(bool ok, const char* field, const std::string& why, double value) {
  if (!ok) throw Error(std::string(field) + ": " + why + ", got " + std::to_string(value));
}
}  // namespace

double LogDistancePathLoss::loss_db(double distance_m) const {
  if (near_field == NearField::kContinued) distance_m = std::max(distance_m, min_distance_m);
  else if (distance_m <= reference_distance_m) return reference_loss_db;
  return reference_loss_db + 10.0 * exponent * std::log10(distance_m / reference_distance_m);
}

void LogDistancePathLoss::validate() const {
  require(std::isfinite(exponent) && exponent > 0.0, "exponent", "must be > 0", exponent);
  require(std::isfinite(reference_distance_m) && reference_distance_m > 0.0, "reference_distance_m",
          "must be > 0", reference_distance_m);
  require(std::isfinite(min_distance_m) && min_distance_m > 0.0 && min_distance_m <= reference_distance_m,
          "min_distance_m", "must be in (0, reference_distance_m]", min_distance_m);
  require(std::isfinite(reference_loss_db), "reference_loss_db", "must be finite", reference_loss_db);
}

double FriisPathLoss::loss_db(double distance_m) const {
  if (distance_m <= 0.0) return min_loss_db;
  const double lambda = wavelength_m(frequency_hz);
  const double numerator = lambda * lambda;
  const double denominator = 16.0 * kPi * kPi * distance_m * distance_m * system_loss;
  return std::max(-10.0 * std::log10(numerator / denominator), min_loss_db);
}

void FriisPathLoss::validate() const {
  require(std::isfinite(frequency_hz) && frequency_hz > 0.0, "frequency_hz", "must be > 0", frequency_hz);
  require(std::isfinite(system_loss) && system_loss >= 1.0, "system_loss", "must be >= 1 (linear)",
          system_loss);
  require(std::isfinite(min_loss_db), "min_loss_db", "must be finite", min_loss_db);
}

}  // namespace rftaxis::radio
