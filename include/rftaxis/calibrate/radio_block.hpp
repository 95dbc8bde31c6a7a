#pragma once
// The calibration as scenario YAML (docs/scenario-format.md): a `radio:` block and a `nodes:` list
// that `--scenario` accepts as they are (add world, robot, taxis). The pooled fit gives the shared
// exponent n; each node's P0 becomes its tx_power_dbm = P0 + L0 with L0 = reference_loss_db, the
// Friis loss at d0 and the carrier frequency (any L0 would do: only P0 = tx_power - L0 is fitted).
// The pooled semivariogram gives shadowing sigma_db and correlation_m (exact Gudmundson:
// min_scale_m 0) and the nugget's sd becomes per-packet noise_sigma_db; fading is `none`, since a
// survey does not resolve lambda/2 (the nugget holds small-scale fading and noise together).
// In a 2-D world (dims 2) the node and robot share z = 0, while the survey was fitted with 3-D
// distances: near_field `continued` with min_distance_m = the mean height between node and
// reading (at most d0) stands in for the height offset, so the law does not peak sharper at the
// node than the survey saw.
// With `pattern` (a survey whose nodes sit above or below the readings: calibrate/maximum.hpp) the
// block is the pooled law with an elevation pattern instead: its shared n, each node's P0 and its
// antenna's elevation_exponent q, and in a 2-D world each node's height_m above the readings' plane
// (the radio then uses the 3-D distance, so near_field continued keeps the fit's d_min). The
// shadowing and nugget stay those of the plain pooled fit's residuals.
#include <string>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/maximum.hpp"

namespace rftaxis::calibrate {

struct RadioBlockOptions {
  int dimensions = 2;           ///< of the scenario it is for: node positions get this many numbers
  double frequency_hz = 2.4e9;  ///< radio.frequency_hz (for L0)
  double mean_height_m = 0.0;   ///< mean |z_node - z_reading| (2-D worlds; see above)
  double min_rssi_dbm = -95.0;  ///< the weakest reading: sensitivity_dbm is set 1 dB below it
  const PatternLaw* pattern = nullptr;  ///< the law with an elevation pattern (see above), or none
};

std::string radio_block_yaml(const Calibration& calibration, const RadioBlockOptions& options);

}  // namespace rftaxis::calibrate
