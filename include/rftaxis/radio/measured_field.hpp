#pragma once
// A node's large-scale field from a measured survey (radio.survey, docs/calibrate.md):
//   mean(x) = P0 - 10 n log10(max(|x_h - x_node|, d_min) / d0) + r(x),    x_h = (x, y, survey height)
// the calibrated log-distance law plus r, the simple-kriged residual of the survey (radio/kriging.hpp)
// with the node's fitted exponential covariance and nugget. r is the Gaussian-process posterior
// mean of the residual field: at the survey's sites it follows the measurements (smoothed by the
// nugget), between them it interpolates, and farther than a few correlation distances from every
// site it falls back to 0, i.e. to the calibrated law alone (beyond max_distance_m exactly 0).
// The measured map is a plane at the survey's height: z of x is not used (a 2-D world's robot
// drives in that plane; in a 3-D world the map is extended vertically unchanged).
// r is precomputed on a grid over the world's bounds (grid_m apart, bilinear in between): the
// Monte Carlo loop reads four numbers per evaluation. posterior_sd_db(x) is the kriging's sd of r
// (the same grid): what the map does not know there.
// What is real and what is synthetic: the law and r are measured (at the survey's resolution, a
// few cm along the path, ~0.1-1 m across it); small-scale fading at lambda/2, per-packet noise,
// quantisation and loss are the scenario's models, layered on top by the Channel and Receiver.
// Immutable; const methods thread-safe.
#include <memory>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/radio/kriging.hpp"

namespace rftaxis::radio {

struct MeasuredLaw {
  double p0_dbm = -40.0;             ///< P0 at d0 [dBm]
  double exponent = 2.0;             ///< n
  double reference_distance_m = 1.0; ///< d0
  double min_distance_m = 0.1;       ///< d_min
  Vec3 node = Vec3::Zero();          ///< the node's 3-D position [m]
  double survey_height_m = 0.0;      ///< z of the measured plane [m]
  double dbm(const Vec3& x) const;   ///< the law at (x, y, survey height)
};

struct FieldGrid {
  Vec2 min = Vec2::Zero(), max = Vec2(10, 10);  ///< area covered [m]; outside it r = 0
  double cell_m = 0.1;
  void validate() const;
};

class MeasuredField {
 public:
  /// Kriges the residuals onto the grid (kriging.predict at every grid point).
  MeasuredField(const MeasuredLaw& law, LocalKriging kriging, const FieldGrid& grid);

  double mean_dbm(const Vec3& x) const { return law_.dbm(x) + residual_db(x); }
  double law_dbm(const Vec3& x) const { return law_.dbm(x); }
  double residual_db(const Vec3& x) const;      ///< r(x), bilinear on the grid
  double posterior_sd_db(const Vec3& x) const;  ///< sd of r(x), bilinear on the grid
  /// The kriging itself at x (no grid): for checking what the grid costs.
  KrigingPrediction residual_exact(const Vec3& x) const;
  const MeasuredLaw& law() const { return law_; }
  const LocalKriging& kriging() const { return kriging_; }
  const FieldGrid& grid() const { return grid_; }
  /// Grid points whose kriging failed (KrigingPrediction::failed): there the residual is 0 and its
  /// sd the prior's, i.e. the fitted law alone. The scenario load notes them per node.
  std::size_t failed_points() const { return failed_points_; }
  std::size_t grid_points() const { return mean_.size(); }

 private:
  double bilinear(const std::vector<float>& v, const Vec3& x) const;
  MeasuredLaw law_;
  LocalKriging kriging_;
  FieldGrid grid_;
  int nx_ = 0, ny_ = 0;
  std::vector<float> mean_, sd_;
  std::size_t failed_points_ = 0;
};

}  // namespace rftaxis::radio
