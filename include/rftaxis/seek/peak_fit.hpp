#pragma once
// Where exactly is the node? (docs/continuous.md "The estimate"). Once the robot has orbited a peak
// it has heard hundreds of packets within a few metres of it. Their centroid is a poor estimate:
// near the node the field flattens (a real near field, or a model's flat top inside d0), and the
// tilt of the shadowing pushes the orbit to the up-slope edge of the flat part. This fits a
// log-distance law with a soft core, the tilt as a nuisance term, to every sample within
// `radius_m` of the orbit centre:
//   y_j = c - 5 n log10(|x_j - q|^2 + s^2) + b . (x_j - x0) + e_j
// (level c, exponent n, tilt b: linear given the node position q and the core s). The core is
// the robot's own assumption, not the world's: the law of a node whose antenna sits s away from
// the robot's plane (height offset, antenna size), which also follows a flat top of radius ~s and
// a law continued to the node (small s). s is profiled over `core_radii_m` (the best fit wins), q
// by a coarse-to-fine search of the ball of `search_radius_m` around x0, the whole fit repeated
// with Huber weights (each reweighting refining the last pass's q locally), k = 1.345 on 1.4826 MAD, so the deep nulls of multipath fading do not pull
// it. A shift of q changes the model on a ring of radius r by a first harmonic of amplitude
// ~ 10 n r / (ln 10 (r^2 + s^2)), a tilt by one of amplitude |b| r: samples spread over 0.5..5 m
// tell them apart.
#include <optional>
#include <span>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/optim/plane_fit.hpp"

namespace rftaxis::seek {

struct PeakFitOptions {
  /// Candidate core radii s [m] of the model (the robot's near-field assumption; scenario-free).
  std::vector<double> core_radii_m = {0.25, 0.5, 1.0, 2.0};
  double radius_m = 5.0;              ///< samples farther than this from x0 are not used
  double search_radius_m = 1.5;       ///< q is sought within this of x0
  int robust_iterations = 3;          ///< Huber reweighting passes after the plain LS one
  double huber_k = 1.345;
  int max_samples = 1500;             ///< more are thinned evenly (the fading decorrelates anyway)
  /// The reference search: every robust pass searches the whole ball on the 0.25 m grid for every
  /// core radius, then 5 cm and 1 cm grids of +-5 steps around the best. Otherwise (the default)
  /// only the first pass searches the ball: it scores the 0.25 m grid for every core on at most 500
  /// of the samples (evenly thinned: the grid picks a cell and a core, it does not resolve the
  /// fading) and the best four again on all of them; every pass then refines
  /// around the last q with its core on all of them, a 5 cm and then a 1 cm grid of +-3 steps
  /// re-centred until its best point is inside (a local minimum of the grid; docs/performance.md).
  bool full_search_every_pass = false;
};

struct PeakFit {
  VecN position;            ///< q, in the samples' frame
  double level_db = 0.0;    ///< c: the model's level inside d0
  double exponent = 0.0;    ///< n
  VecN tilt_db_per_m;       ///< b
  double residual_scale_db = 0.0;  ///< robust sigma of the residuals
  double core_m = 0.0;             ///< s: the core radius that fitted best
  int samples = 0;
};

/// nullopt when fewer than 20 samples lie within `radius_m`, the fitted exponent is not positive
/// (no peak), or the best q lies on the edge of the search ball (the peak is elsewhere).
std::optional<PeakFit> fit_log_distance_peak(std::span<const optim::PlaneSample> samples, const VecN& x0,
                                             const PeakFitOptions& options = {});

}  // namespace rftaxis::seek
