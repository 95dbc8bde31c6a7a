#include "rftaxis/calibrate/radio_block.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "rftaxis/radio/path_loss.hpp"

namespace rftaxis::calibrate {
namespace {

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  std::string t = s.str();
  while (t.find('.') != std::string::npos && (t.back() == '0')) t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t == "-0" ? "0" : t;
}

}  // namespace

std::string radio_block_yaml(const Calibration& c, const RadioBlockOptions& o) {
  const auto& law = c.options.law;
  const radio::FriisPathLoss friis{o.frequency_hz, 1.0, 0.0};
  const double l0 = friis.loss_db(law.reference_distance_m);
  const auto& v = c.pooled.pooled.model;
  std::ostringstream y;
  y << "# rftaxis calibrate: " << c.source << "\n"
    << "# " << c.readings << " readings of " << c.nodes.size() << " nodes at " << c.stops << " stops, "
    << num(c.path_length_m, 1) << " m of path. Pooled fit: one exponent n, P0 per node at d0 = "
    << num(law.reference_distance_m) << " m,\n"
    << "# tx_power_dbm = P0 + reference_loss_db. " << std::lround(100 * c.options.confidence)
    << " % intervals (parametric bootstrap-t) in the comments.\n"
    << "radio:\n"
    << "  frequency_hz: " << o.frequency_hz << "\n"
    << "  path_loss:\n"
    << "    model: log_distance\n"
    << "    exponent: ";
  if (o.pattern)
    y << num(o.pattern->exponent) << "  # pooled law with an elevation pattern per node (plain law: "
      << num(c.pooled.exponent.value) << ")\n";
  else
    y << num(c.pooled.exponent.value) << "  # [" << num(c.pooled.exponent.interval.lo, 3) << ", "
      << num(c.pooled.exponent.interval.hi, 3) << "]\n";
  y << "    reference_distance_m: " << num(law.reference_distance_m) << "\n"
    << "    reference_loss_db: " << num(l0) << "  # Friis at d0\n";
  if (o.pattern) {
    y << "    near_field: continued\n"
      << "    min_distance_m: " << num(law.min_distance_m, 3) << "  # the fit's d_min; the nodes' heights are explicit\n";
  } else if (o.dimensions == 2 && o.mean_height_m > 0.0) {
    y << "    near_field: continued\n"
      << "    min_distance_m: " << num(std::clamp(o.mean_height_m, law.min_distance_m, law.reference_distance_m), 3)
      << "  # mean node-to-reading height, for the 2-D world's horizontal distances\n";
  }
  y << "  shadowing:\n"
    << "    sigma_db: " << num(v.sigma_db(), 3) << "  # pooled semivariogram, partial sill\n"
    << "    correlation_m: " << num(v.range_m, 3) << "\n"
    << "    min_scale_m: 0  # exact Gudmundson (exponential) correlation, as fitted\n"
    << "  fading: {model: none}  # a survey does not resolve lambda/2: the nugget holds it\n"
    << "  noise_sigma_db: " << num(v.nugget_sd_db(), 3) << "  # the nugget: small-scale fading + measurement\n"
    << "  quantization_db: 0\n"
    << "  sensitivity_dbm: " << num(o.min_rssi_dbm - 1.0, 1) << "  # 1 dB below the weakest reading\n"
    << "nodes:\n";
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const auto& n = c.nodes[i];
    const auto& p0 = c.pooled.p0_dbm[i];
    y << "  - {name: " << n.name << ", position: [" << num(n.position.x()) << ", " << num(n.position.y());
    if (o.dimensions == 3) y << ", " << num(n.position.z());
    if (o.pattern) {
      y << "], tx_power_dbm: " << num(o.pattern->p0_dbm[i] + l0, 3);
      if (o.dimensions == 2) y << ", height_m: " << num(o.pattern->height_m[i], 3);
      y << ", antenna: {elevation_exponent: " << num(o.pattern->q[i], 3) << "}}  # P0 " << num(o.pattern->p0_dbm[i], 2)
        << " dBm; plain law P0 " << num(p0.value, 2) << " dBm [" << num(p0.interval.lo, 2) << ", " << num(p0.interval.hi, 2) << "]";
    } else {
      y << "], tx_power_dbm: " << num(p0.value + l0, 3) << "}  # P0 " << num(p0.value, 2) << " dBm ["
        << num(p0.interval.lo, 2) << ", " << num(p0.interval.hi, 2) << "]";
    }
    if (o.dimensions == 2) y << ", z " << num(n.position.z());
    y << "\n";
  }
  return y.str();
}

}  // namespace rftaxis::calibrate
