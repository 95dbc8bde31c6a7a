#include "rftaxis/radio/measurement.hpp"

#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::radio {

void MeasurementSpec::validate() const {
  auto fail = [](const char* key, const char* why, double v) {
    throw Error(std::string(key) + ": " + why + ", got " + std::to_string(v));
  };
  if (!(std::isfinite(noise_sigma_db) && noise_sigma_db >= 0.0)) fail("noise_sigma_db", "must be >= 0", noise_sigma_db);
  if (!(std::isfinite(quantization_db) && quantization_db >= 0.0)) fail("quantization_db", "must be >= 0", quantization_db);
  if (!std::isfinite(sensitivity_dbm)) fail("sensitivity_dbm", "must be finite", sensitivity_dbm);
  if (!(std::isfinite(packet_rate_hz) && packet_rate_hz > 0.0)) fail("packet_rate_hz", "must be > 0", packet_rate_hz);
  if (!(packet_loss >= 0.0 && packet_loss < 1.0)) fail("packet_loss", "must be in [0, 1)", packet_loss);
}

Receiver::Receiver(const MeasurementSpec& spec) : spec_(spec) { spec_.validate(); }

double quantize_db(double value_db, double step_db) {
  if (step_db <= 0.0) return value_db;
  return std::round(value_db / step_db) * step_db;
}

Receiver::PacketDraw Receiver::draw(Rng& rng) const {
  PacketDraw d;
  d.noise_db = spec_.noise_sigma_db * rng.normal();  // normal() uses 2 draws
  d.dropped = rng.uniform() < spec_.packet_loss;
  return d;
}

std::optional<double> Receiver::reading(double true_dbm, const PacketDraw& d) const {
  const double noisy = true_dbm + d.noise_db;
  if (d.dropped || noisy < spec_.sensitivity_dbm) return std::nullopt;
  return quantize_db(noisy, spec_.quantization_db);
}

std::optional<double> Receiver::read_dbm(double true_dbm, Rng& rng) const { return reading(true_dbm, draw(rng)); }

}  // namespace rftaxis::radio
