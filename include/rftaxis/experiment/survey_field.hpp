#pragma once
// radio.survey: a measured survey as the field of the scenario's nodes (docs/scenario-format.md,
// docs/calibrate.md). At load, for every scenario node the survey has, the log-distance law is
// fitted to the node's readings (3-D distances to the position in the survey's node file), the
// residuals' semivariogram gets its exponential model with nugget, and the residuals are kriged
// onto a grid over world.bounds (radio/measured_field.hpp). Nodes the survey lacks keep the
// synthetic model.
//
//   radio:
//     survey:
//       file: ../surveys/kolakowski_flat_survey.csv   # tidy survey CSV (relative to the scenario)
//       nodes: ../surveys/kolakowski_flat_anchors.csv # node,x_m,y_m,z_m: the nodes' 3-D positions
//       neighbours: 32          # kriging neighbours
//       grid_m: 0.1             # kriging grid spacing [m]
//       reference_distance_m: 1 # d0 of the law
//       min_distance_m: 0.1     # d_min of the law
//       max_lag_m: 0            # semivariogram lags (0: half the survey's diagonal)
//
// Every reading must lie within world.bounds (x, y), and a scenario node's position must be the
// survey's node position (x, y within 1 cm): otherwise a ConfigError.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "rftaxis/radio/measured_field.hpp"

namespace rftaxis::experiment {

struct SurveyFieldSpec {
  std::string file;        ///< as written in the scenario
  std::string nodes_file;  ///< as written
  int neighbours = 32;
  double grid_m = 0.1;
  double reference_distance_m = 1.0;
  double min_distance_m = 0.1;
  double max_lag_m = 0.0;
  double bin_width_m = 0.2;
};

/// What the load fitted, per scenario node (null field: synthetic node).
struct SurveyFieldNode {
  std::string name;
  std::size_t readings = 0;
  double p0_dbm = 0, exponent = 0;
  double sigma_db = 0, correlation_m = 0, nugget_db = 0;
  std::shared_ptr<const radio::MeasuredField> field;
};

/// The measured fields radio.survey builds, kept across the loads of one sweep (issue 26: a sweep
/// over a survey-backed scenario read and kriged the survey once per point, twice over). Entries are
/// keyed by everything the fields depend on (the survey and node files' paths, radio.survey's
/// numbers, world.bounds, the scenario's nodes), so points that change any of it get their own.
/// The files are assumed not to change while it lives (a sweep hashes them into its identity).
/// Thread-safe; an entry is built once, under the lock.
class SurveyFieldCache {
 public:
  struct Entry {
    std::vector<std::shared_ptr<const radio::MeasuredField>> measured;  ///< per scenario node (null: synthetic)
    std::vector<SurveyFieldNode> nodes;                                 ///< Scenario::survey_nodes
    std::vector<std::string> notes;                                     ///< the load's notes on the survey
  };
  /// The entry of `key`, from `build` the first time (an exception leaves no entry).
  std::shared_ptr<const Entry> get(const std::string& key, const std::function<Entry()>& build);
  /// How many entries were built (a survey read and kriged).
  std::size_t builds() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const Entry>> entries_;
};

}  // namespace rftaxis::experiment
