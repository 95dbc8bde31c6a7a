#pragma once
// Output of `rftaxis calibrate`: the Markdown tables and the figures (the JSON report is the
// library's: experiment/calibration_run.hpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <vector>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/held_out.hpp"
#include "rftaxis/calibrate/maximum.hpp"
#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::cli {

/// Per-node and pooled table (Markdown).
void print_calibration_table(std::ostream& out, const calibrate::Calibration& c);
void print_held_out_table(std::ostream& out, const std::vector<calibrate::HeldOutRow>& rows);
void print_maximum_table(std::ostream& out, const std::vector<calibrate::MaximumAnalysis>& rows);
/// elevation.png: the plain law's mean residual by elevation angle, per node, with 10 q log10(cos psi).
void render_elevation_figure(const std::vector<calibrate::MaximumAnalysis>& rows, const std::filesystem::path& dir);

/// law_NODE.png (RSSI vs distance, fit, band), semivariogram_NODE.png, residuals_NODE.png (map),
/// semivariogram_pooled.png. `scenario`: its walls and map outline are drawn on the maps.
void render_calibration_figures(const calibrate::Calibration& c, const calibrate::Survey& survey,
                                const experiment::Scenario* scenario, const std::filesystem::path& dir);

}  // namespace rftaxis::cli
