#pragma once
// `rftaxis bench --flat`: the measured Kolakowski flat (bench/flat/anchorK.yaml, radio.survey) as its
// own table, with the same columns as the synthetic rows (run_quality_suite: success and errors
// against the anchor, the seek optimum), and a second table against the measured map's maximum:
// the point of the robot's free space where the anchor's measured large-scale field is strongest
// (docs/calibrate.md, "Where is the maximum?"). Taxis climbs the field, so it ends near the
// maximum; a user who wants to find the node reads the first table.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <vector>

#include "bench_suite.hpp"

namespace rftaxis::cli {

struct FlatMaximumRow {
  std::string scenario, algorithm;
  std::uint64_t runs = 0;
  bool available = true;
  Vec2 maximum = Vec2::Zero();      ///< the measured field's maximum over the robot's free space [m]
  double maximum_from_node_m = 0;   ///< its horizontal distance from the anchor
  double success_vs_node = 0, success_vs_maximum = 0;  ///< final position within success_radius_m
  double final_error_vs_maximum_median_m = 0, estimate_error_vs_maximum_median_m = 0;
};

/// The maximum of node `seek`'s large-scale field (channel.mean_dbm) over the free cells (robot
/// radius included) of a 0.05 m grid over the world bounds.
Vec2 field_maximum(const experiment::Scenario& s);

std::vector<FlatMaximumRow> run_flat_maximum_suite(const std::vector<std::filesystem::path>& scenarios,
                                                   const QualityOptions& options);
void print_flat_maximum_table(std::ostream& out, const std::vector<FlatMaximumRow>& rows);
nlohmann::json flat_maximum_json(const std::vector<FlatMaximumRow>& rows);

}  // namespace rftaxis::cli
