#pragma once
// `rftaxis calibrate` as one library call (docs/calibrate.md): a survey CSV and node positions in,
// the fit, the held-out prediction, the where-is-the-maximum analysis, the radio block and the
// JSON report out. The CLI writes and prints what it returns; the Python binding returns it.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/held_out.hpp"
#include "rftaxis/calibrate/maximum.hpp"
#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/io/survey_csv.hpp"

namespace rftaxis::experiment {

struct CalibrationRequest {
  std::filesystem::path survey;  ///< tidy CSV: x_m,y_m[,z_m],node,rssi_dbm[,time_s]
  /// Node positions given one by one (the CLI's --node), taken first; errors name `nodes_source`.
  std::vector<io::NodePosition> nodes;
  std::string nodes_source = "--node";
  std::filesystem::path nodes_file;  ///< node,x_m,y_m[,z_m] CSV (--nodes); empty: none
  std::optional<Scenario> scenario;  ///< its nodes last; its bounds must hold every reading
  std::filesystem::path test;        ///< a held-out survey to predict (--test); empty: none
  calibrate::CalibrationOptions fit;
  std::size_t min_readings = calibrate::kMinReadingsPerNode;
  int neighbours = 32;          ///< kriging neighbours of the held-out prediction
  bool global_kriging = false;  ///< also the global kriging predictor
  bool maximum = true;          ///< the where-is-the-maximum analysis
};

struct CalibrationRun {
  calibrate::Survey survey;
  std::size_t skipped_empty_rssi = 0;
  calibrate::Calibration calibration;
  std::vector<calibrate::HeldOutRow> held_out;     ///< empty without a test survey
  std::vector<calibrate::MaximumAnalysis> maxima;  ///< empty with maximum = false
  std::string radio_yaml;                          ///< the radio: block and nodes: list a scenario accepts (radio.yaml)
  nlohmann::json report;                           ///< calibration.json (= `rftaxis calibrate --json`)
};

/// Throws ConfigError (FILE:LINE: KEY: REASON) for bad input, rftaxis::Error when a fit is impossible.
CalibrationRun run_calibration(const CalibrationRequest& request);

nlohmann::json calibration_json(const calibrate::Calibration& c);
nlohmann::json held_out_json(const std::vector<calibrate::HeldOutRow>& rows);
nlohmann::json maximum_json(const std::vector<calibrate::MaximumAnalysis>& rows);

}  // namespace rftaxis::experiment
