#pragma once
// The log-distance law fitted to a survey (Rappaport eq. 4.68, in received power):
//   RSSI(d) = P0 - 10 n log10(d / d0) + e,     d = |x - x_node| clamped below at d_min,
// with d0 a stated reference distance (1 m by default: P0 is the power 1 m from the node) and e the
// residual (shadowing + small-scale fading + measurement noise). Linear in (P0, n): ordinary least
// squares (calibrate/regression.hpp).
//  - per node: its own P0 and n;
//  - pooled:   one exponent n shared by every node, and a P0 per node (their transmit powers and
//              antennas differ; the building's attenuation with distance is the common part).
#include <string>
#include <vector>

#include "rftaxis/calibrate/regression.hpp"
#include "rftaxis/calibrate/survey.hpp"

namespace rftaxis::calibrate {

struct LawOptions {
  double reference_distance_m = 1.0;  ///< d0 [m]
  double min_distance_m = 0.1;        ///< d_min [m]: distances below are clamped (log10(0) guard)
  void validate() const;
};

/// -10 log10(max(d, d_min) / d0): the regressor of n.
double law_regressor(double distance_m, const LawOptions& options);

/// Rows: one per reading; columns [1, -10 log10(d/d0)]; group 0.
RegressionProblem node_problem(const NodeSurvey& node, const LawOptions& options);
/// Rows: every node's readings; columns [indicator of node 0, ..., of node k-1, -10 log10(d/d0)];
/// group = node index.
RegressionProblem pooled_problem(const Survey& survey, const LawOptions& options);

/// A fitted law for one node.
struct Law {
  double p0_dbm = 0.0;    ///< P0: power at d0 [dBm]
  double exponent = 2.0;  ///< n
  double reference_distance_m = 1.0;
  double min_distance_m = 0.1;
  double predict_dbm(double distance_m) const;
};

}  // namespace rftaxis::calibrate
