#pragma once
// Prediction of readings the calibration did not see (a held-out survey at other places and
// times), per node: (a) the fitted law alone, (b) the law plus the simple-kriged residual of the
// calibration survey (radio/kriging.hpp, with the node's fitted exponential covariance and
// nugget). Where the residuals are spatially correlated (b) should win; the floor of either is
// the nugget (a new reading carries its own small-scale fading and noise).
#include <string>
#include <vector>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/radio/kriging.hpp"

namespace rftaxis::calibrate {

struct HeldOutRow {
  std::string node;
  std::size_t readings = 0;
  double law_rmse_db = 0, law_median_abs_db = 0;
  double kriged_rmse_db = 0, kriged_median_abs_db = 0;
  double global_rmse_db = -1, global_median_abs_db = -1;  ///< the global predictor (with global = true; -1 otherwise)
  double mean_posterior_sd_db = 0;  ///< mean kriging sd of S at the test readings
  /// sd of the standardised errors (y - prediction) / sqrt(sd^2 + nugget^2): about 1 when the
  /// kriging's own uncertainty is right.
  double z_sd = 0;
  std::vector<double> law_error_db, kriged_error_db;  ///< per test reading: y - prediction
};

/// `test` must name the calibration's nodes (in any order; nodes missing from it are skipped).
/// With `global`, also the global kriging predictor over every site (what the local one approximates).
std::vector<HeldOutRow> held_out_prediction(const Calibration& calibration, const Survey& training, const Survey& test,
                                            const radio::KrigingOptions& kriging = {}, bool global = false);

/// The kriging of one node's calibration residuals with its fitted covariance.
radio::LocalKriging residual_kriging(const NodeCalibration& node, const NodeSurvey& training,
                                     const radio::KrigingOptions& kriging = {});

}  // namespace rftaxis::calibrate
