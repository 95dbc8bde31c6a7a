#pragma once
// `rftaxis bench`, algorithm quality: every taxis algorithm on a fixed suite of scenarios, N Monte
// Carlo episodes each, all algorithms of a scenario on the same master seed (common random
// numbers: episode k of every algorithm sees the same world and the same noise streams).
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::cli {

/// One algorithm as scenario overrides (taxis.algorithm, taxis.estimator).
struct AlgorithmVariant {
  std::string label;                             ///< e.g. "fdsa/linear_fit"
  std::vector<experiment::Override> overrides;
  bool may_be_missing = false;  ///< still being added: a ConfigError from it is a note, not a failure
};

/// fdsa/central_difference, fdsa/linear_fit, spsa, rdsa, chemotaxis, continuous.
std::vector<AlgorithmVariant> bench_algorithms();

/// The scenario files of a suite directory (*.yaml, sorted by name). Throws ConfigError if none.
std::vector<std::filesystem::path> suite_files(const std::filesystem::path& dir);

/// The columns of the table (medians over the episodes unless named otherwise).
struct QualityRow {
  std::string scenario, algorithm;
  std::uint64_t seed = 0, runs = 0;
  bool available = true;  ///< false: the algorithm is not available (note says why)
  std::string note;
  double success_rate = 0, final_error_median_m = 0, final_error_p90_m = 0, estimate_error_median_m = 0,
         path_ratio_median = 0, reach_ratio_median = 0, packets_median = 0, time_median_s = 0;
  double half_radius_rate = 0;      ///< reported estimate within half the success radius
  double local_ascent_ceiling = 0;  ///< worlds where noise-free steepest ascent reaches the optimum
  double ascent_reach_ratio_median = 0;  ///< that ascent's reach ratio (inf where trapped)
  double noticed_reach_ratio_median = 0;  ///< reach ratio of passes the robot noticed (inf: most not)
  double arrival_rate = 0;                ///< episodes where the robot declared it was there
  double geodesic_median_m = 0;           ///< what the path and reach ratios are against
  double contacts_median = 0, contacts_p90 = 0;
  std::uint64_t wall_crossings = 0;       ///< summed (must be 0)
  double wall_s = 0;  ///< how long the row took to compute
};

struct QualityOptions {
  std::uint64_t runs = 100;
  int threads = 1;
  std::optional<std::uint64_t> seed;  ///< default: each scenario's own seed
  /// Called before each row (scenario, algorithm) for progress.
  std::function<void(const std::string&, const std::string&)> on_row;
};

std::vector<QualityRow> run_quality_suite(const std::vector<std::filesystem::path>& scenarios,
                                          const QualityOptions& options);

void print_quality_table(std::ostream& out, const std::vector<QualityRow>& rows);
nlohmann::json quality_json(const std::vector<QualityRow>& rows);

}  // namespace rftaxis::cli
