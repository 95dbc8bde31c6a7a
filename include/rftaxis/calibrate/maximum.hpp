#pragma once
// Where is the maximum? A node mounted above the receiver's plane, with an antenna whose gain falls
// towards its nadir, is heard best not beneath it but on a ring around it. The analysis per node:
//  - the strongest `top_fraction` of the readings and their horizontal distance from the node, and
//    the closest the survey passed (so a far maximum is not for want of readings near the node);
//  - the law with an elevation pattern, fitted as one linear model (calibrate/correlated_fit.hpp,
//    bootstrap-t intervals):
//      RSSI = P0 - 10 n log10(d / d0) + 10 q log10(cos psi),   cos psi = d_h / d
//    psi the elevation of the node seen from the reading, d the 3-D and d_h the horizontal distance
//    (clamped below at 5 cm); q = 0 is an isotropic antenna, q > 0 a gain cos^q psi that falls
//    towards the nadir (a vertical half-wave dipole is about q = 2-3 near the horizon);
//  - where that law peaks in the receiver's plane, h the node's height above it:
//      d/du [5 q log10 u - 5 (n + q) log10(u + h^2)] = 0,  u = d_h^2   =>   d_h* = h sqrt(q / n)
//    (for q <= 0 the peak is beneath the node, d_h* = 0);
//  - the plain law's residuals binned by elevation angle (the figure).
#include <string>
#include <vector>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/survey.hpp"

namespace rftaxis::calibrate {

struct ElevationBin {
  double elevation_deg = 0.0;   ///< bin centre
  double mean_residual_db = 0.0;
  std::size_t readings = 0;
};

struct MaximumAnalysis {
  std::string node;
  std::size_t top_readings = 0;
  double top_distance_min_m = 0, top_distance_median_m = 0, top_distance_max_m = 0;  ///< horizontal
  double closest_pass_m = 0;  ///< horizontal
  double height_m = 0;        ///< node z - mean reading z
  Estimate p0_dbm, exponent, pattern_q;
  double ring_radius_m = 0;   ///< h sqrt(q / n), 0 for q <= 0
  Interval ring_radius_interval;  ///< from q's interval (n at its estimate)
  double law_residual_sd_db = 0, pattern_residual_sd_db = 0;
  std::vector<ElevationBin> by_elevation;
};

struct MaximumOptions {
  double top_fraction = 0.01;
  double elevation_bin_deg = 5.0;
};

/// 10 log10(cos psi) for a reading at `offset` = reading - node: the regressor of q, the same gain as
/// the radio model's radio::ElevationPattern with q = 1 (so a fitted q means the same thing there).
double pattern_regressor(const Vec3& offset);

/// The pooled law with an elevation pattern per node: what the synthetic radio model needs to put
/// the maximum where the survey saw it (radio/antenna.hpp):
///   RSSI = P0_node - 10 n log10(d / d0) + 10 q_node log10(cos psi),
/// one exponent n shared by every node, P0 and q per node, by OLS. q is bounded below by 0 (the
/// model's isotropic antenna): a node whose q comes out negative is refitted isotropic. Point
/// estimates; the intervals of q are where_is_the_maximum's, per node.
struct PatternLaw {
  double exponent = 2.0;            ///< shared n
  std::vector<double> p0_dbm;       ///< per node (survey order), at d0
  std::vector<double> q;            ///< per node, >= 0
  std::vector<double> height_m;     ///< per node: node z - mean reading z
  double residual_sd_db = 0.0;
};
PatternLaw fit_pattern_law(const Survey& survey, const LawOptions& options);

/// One analysis per node of `calibration` (its options: d0, d_min, confidence, bootstrap, seed).
std::vector<MaximumAnalysis> where_is_the_maximum(const Calibration& calibration, const Survey& survey,
                                                  const MaximumOptions& options = {});

}  // namespace rftaxis::calibrate
