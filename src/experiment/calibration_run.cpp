#include "rftaxis/experiment/calibration_run.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "rftaxis/calibrate/maximum.hpp"
#include "rftaxis/calibrate/radio_block.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/summary_json.hpp"

namespace rftaxis::experiment {
namespace {

nlohmann::json interval_json(const calibrate::Interval& i) { return {finite_or_null(i.lo), finite_or_null(i.hi)}; }

nlohmann::json estimate_json(const calibrate::Estimate& e) {
  return {{"value", e.value},
          {"interval", interval_json(e.interval)},
          {"normal", interval_json(e.normal)},
          {"path_blocks", interval_json(e.path_blocks)},
          {"ols_iid", interval_json(e.ols_iid)}};
}

// The bootstrap-t as run (issue 26): how S* was drawn ("cholesky": exact Gaussian draws; "spectral":
// the approximate cosine sum used above 3000 sites; "mixed" when groups differ), replicates drawn,
// kept (refitted) and left out (a replicate whose semivariogram could not be fitted).
nlohmann::json bootstrap_json(int drawn, int kept, const std::vector<std::string>& draws) {
  std::string method = drawn == 0 ? "none" : draws.empty() ? "" : draws.front();
  for (const auto& d : draws)
    if (d != method) method = "mixed";
  return {{"method", method}, {"replicates", drawn}, {"kept", kept}, {"left_out", drawn - kept}};
}

nlohmann::json spatial_json(const calibrate::SpatialSummary& s) {
  const auto& m = s.model;
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : s.semivariogram)
    bins.push_back({{"lag_m", b.lag_m}, {"gamma_db2", b.gamma_db2}, {"pairs", b.pairs}});
  const auto& r = s.residuals;
  const auto& raw = s.variogram.model;
  return {{"shadowing_sigma_db", m.sigma_db()},
          {"correlation_m", m.range_m},
          {"nugget_sd_db", m.nugget_sd_db()},
          {"variogram_fit",
           {{"raw",
             {{"shadowing_sigma_db", raw.sigma_db()},
              {"correlation_m", raw.range_m},
              {"nugget_sd_db", raw.nugget_sd_db()}}},
            {"converged", s.variogram.converged},
            {"lm_status", s.variogram.lm_status},
            {"rms_relative_error", s.variogram.rms_relative_error},
            {"message", s.variogram.message}}},
          {"effective_readings", s.effective_readings},
          {"semivariogram", bins},
          {"residuals",
           {{"count", r.count},
            {"mean_db", r.mean_db},
            {"sd_db", r.sd_db},
            {"robust_sd_db", r.mad_sd_db},
            {"skewness", r.skewness},
            {"excess_kurtosis", r.excess_kurtosis},
            {"jarque_bera", r.jarque_bera},
            {"anderson_darling", r.anderson_darling},
            {"quantiles_db",
             {{"p01", r.p01_db}, {"p05", r.p05_db}, {"p50", r.p50_db}, {"p95", r.p95_db}, {"p99", r.p99_db}}}}}};
}

}  // namespace

nlohmann::json calibration_json(const calibrate::Calibration& c) {
  const auto& o = c.options;
  nlohmann::json j;
  j["survey"] = {
      {"source", c.source}, {"readings", c.readings}, {"stops", c.stops}, {"path_length_m", c.path_length_m}};
  j["options"] = {{"reference_distance_m", o.law.reference_distance_m},
                  {"min_distance_m", o.law.min_distance_m},
                  {"bin_width_m", o.semivariogram.bin_width_m},
                  {"max_lag_m", o.semivariogram.max_lag_m},
                  {"confidence", o.confidence},
                  {"bootstrap_resamples", o.bootstrap_resamples},
                  {"block_resamples", o.block_resamples},
                  {"seed", o.seed}};
  j["intervals"] = {{"interval", "parametric bootstrap-t under the fitted covariance (the one to read)"},
                    {"normal", "estimate +- z sd, sandwich covariance under the fitted variogram"},
                    {"path_blocks", "moving-block bootstrap along the survey path (percentile)"},
                    {"ols_iid", "ordinary least squares, independent readings (far too narrow)"}};
  nlohmann::json nodes = nlohmann::json::array();
  for (const auto& n : c.nodes) {
    nodes.push_back({{"name", n.name},
                     {"position", {n.position.x(), n.position.y(), n.position.z()}},
                     {"readings", n.readings},
                     {"sites", n.sites},
                     {"distance_m", {{"min", n.min_distance_m}, {"max", n.max_distance_m}}},
                     {"p0_dbm", estimate_json(n.p0_dbm)},
                     {"exponent", estimate_json(n.exponent)},
                     {"spatial", spatial_json(n.spatial)},
                     {"block_m", n.block_m},
                     {"blocks", n.blocks},
                     {"bootstrap_used", n.bootstrap_used},
                     {"bootstrap", bootstrap_json(n.bootstrap_resamples, n.bootstrap_used, {n.bootstrap_draws})}});
  }
  j["nodes"] = nodes;
  nlohmann::json p0 = nlohmann::json::array(), per_node = nlohmann::json::array();
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    p0.push_back({{"name", c.nodes[i].name}, {"p0_dbm", estimate_json(c.pooled.p0_dbm[i])}});
    per_node.push_back({{"name", c.nodes[i].name}, {"spatial", spatial_json(c.pooled.nodes[i])}});
  }
  j["pooled"] = {{"exponent", estimate_json(c.pooled.exponent)},
                 {"p0", p0},
                 {"nodes", per_node},
                 {"spatial", spatial_json(c.pooled.pooled)},
                 {"block_m", c.pooled.block_m},
                 {"bootstrap_used", c.pooled.bootstrap_used},
                 {"bootstrap", bootstrap_json(c.pooled.bootstrap_resamples, c.pooled.bootstrap_used,
                                              c.pooled.bootstrap_draws)}};
  return j;
}

nlohmann::json held_out_json(const std::vector<calibrate::HeldOutRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"node", r.node},
                 {"readings", r.readings},
                 {"law", {{"rmse_db", r.law_rmse_db}, {"median_abs_db", r.law_median_abs_db}}},
                 {"law_kriging", {{"rmse_db", r.kriged_rmse_db}, {"median_abs_db", r.kriged_median_abs_db}}},
                 {"law_global_kriging",
                  r.global_rmse_db < 0
                      ? nlohmann::json(nullptr)
                      : nlohmann::json{{"rmse_db", r.global_rmse_db}, {"median_abs_db", r.global_median_abs_db}}},
                 {"mean_posterior_sd_db", r.mean_posterior_sd_db},
                 {"z_sd", r.z_sd}});
  return a;
}

nlohmann::json maximum_json(const std::vector<calibrate::MaximumAnalysis>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : r.by_elevation)
      bins.push_back(
          {{"elevation_deg", b.elevation_deg}, {"mean_residual_db", b.mean_residual_db}, {"readings", b.readings}});
    a.push_back({{"node", r.node},
                 {"top_readings", r.top_readings},
                 {"top_distance_m",
                  {{"min", r.top_distance_min_m}, {"median", r.top_distance_median_m}, {"max", r.top_distance_max_m}}},
                 {"closest_pass_m", r.closest_pass_m},
                 {"height_m", r.height_m},
                 {"with_pattern",
                  {{"p0_dbm", estimate_json(r.p0_dbm)},
                   {"exponent", estimate_json(r.exponent)},
                   {"q", estimate_json(r.pattern_q)}}},
                 {"ring_radius_m", r.ring_radius_m},
                 {"ring_radius_interval_m", interval_json(r.ring_radius_interval)},
                 {"residual_sd_db", {{"law", r.law_residual_sd_db}, {"law_with_pattern", r.pattern_residual_sd_db}}},
                 {"residual_by_elevation", bins}});
  }
  return a;
}

CalibrationRun run_calibration(const CalibrationRequest& o) {
  const io::SurveyCsv csv = io::read_survey_csv(o.survey);
  const std::optional<Scenario>& scenario = o.scenario;
  // Node positions: the explicit ones first, then the positions file, then the scenario's nodes. A
  // node given a position explicitly must have readings; a scenario may name nodes the survey lacks.
  std::vector<io::NodePosition> positions;
  std::vector<std::string> sources;
  auto add = [&](const io::NodePosition& p, const std::string& source) {
    for (const auto& q : positions)
      if (q.name == p.name) return;
    positions.push_back(p);
    sources.push_back(source);
  };
  for (const auto& p : o.nodes) add(p, o.nodes_source);
  if (!o.nodes_file.empty())
    for (const auto& p : io::read_node_positions_csv(o.nodes_file)) add(p, o.nodes_file.string());
  if (scenario)
    for (const auto& n : scenario->channel.nodes) add({n.name, n.position, 0}, scenario->source);
  std::vector<io::NodePosition> used;
  const std::string positions_source = sources.empty() ? o.nodes_source : sources.front();
  for (const auto& name : csv.nodes)
    for (const auto& p : positions)
      if (p.name == name) used.push_back(p);
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (sources[i] != (scenario ? scenario->source : "") &&
        std::find(csv.nodes.begin(), csv.nodes.end(), positions[i].name) == csv.nodes.end())
      throw ConfigError(sources[i], positions[i].line, "node",
                        "node '" + positions[i].name + "' has no readings in " + csv.file);
  if (scenario)
    for (const auto& r : csv.rows)
      if (!scenario->world.contains(scenario->world.dimensions == 3 ? r.position
                                                                    : Vec3(r.position.x(), r.position.y(), 0.0)))
        throw ConfigError(csv.file, r.line, "x_m", "reading outside world.bounds of " + scenario->source);

  CalibrationRun run;
  run.survey = calibrate::make_survey(csv, used, positions_source, o.min_readings);
  run.skipped_empty_rssi = csv.skipped_empty_rssi;
  run.calibration = calibrate::calibrate(run.survey, o.fit);
  run.report = calibration_json(run.calibration);
  run.report["survey"]["skipped_empty_rssi"] = csv.skipped_empty_rssi;

  calibrate::RadioBlockOptions rb;
  rb.dimensions = scenario ? scenario->world.dimensions : 2;
  rb.frequency_hz = scenario ? scenario->channel.frequency_hz : 2.4e9;
  double height = 0.0, weakest = 0.0;
  std::size_t count = 0;
  for (const auto& n : run.survey.nodes)
    for (const auto& r : n.readings)
      height += std::abs(n.position.z() - r.position.z()), ++count, weakest = std::min(weakest, r.rssi_dbm);
  rb.mean_height_m = count ? height / static_cast<double>(count) : 0.0;
  rb.min_rssi_dbm = weakest;
  // Nodes above (or below) the readings: the block carries their heights and antenna patterns, so
  // the synthetic model puts the maximum where the survey saw it (docs/calibrate.md).
  std::optional<calibrate::PatternLaw> pattern;
  if (rb.mean_height_m > 0.0) {
    pattern = calibrate::fit_pattern_law(run.survey, o.fit.law);
    rb.pattern = &*pattern;
    run.report["pattern_law"] = {{"exponent", pattern->exponent}, {"p0_dbm", pattern->p0_dbm}, {"q", pattern->q},
                                 {"height_m", pattern->height_m}, {"residual_sd_db", pattern->residual_sd_db}};
  }
  run.radio_yaml = calibrate::radio_block_yaml(run.calibration, rb);

  if (!o.test.empty()) {
    const calibrate::Survey test = calibrate::make_survey(io::read_survey_csv(o.test), used, positions_source, 1);
    radio::KrigingOptions ko;
    ko.neighbours = o.neighbours;
    run.held_out = calibrate::held_out_prediction(run.calibration, run.survey, test, ko, o.global_kriging);
    run.report["held_out"] = {
        {"source", o.test.string()}, {"neighbours", o.neighbours}, {"nodes", held_out_json(run.held_out)}};
  }
  if (o.maximum) {
    run.maxima = calibrate::where_is_the_maximum(run.calibration, run.survey);
    run.report["maximum"] = maximum_json(run.maxima);
  }
  return run;
}

}  // namespace rftaxis::experiment
