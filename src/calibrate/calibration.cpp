#include "rftaxis/calibrate/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

void CalibrationOptions::validate() const {
  law.validate();
  semivariogram.validate();
  if (!(confidence > 0.0 && confidence < 1.0)) throw Error("confidence: must be in (0, 1), got " + std::to_string(confidence));
  if (bootstrap_resamples != 0 && bootstrap_resamples < 50)
    throw Error("bootstrap resamples: must be 0 (normal intervals only) or >= 50, got " + std::to_string(bootstrap_resamples));
  if (block_resamples < 50) throw Error("block resamples: must be >= 50, got " + std::to_string(block_resamples));
  if (!std::isfinite(block_m)) throw Error("block_m: must be finite");
  if (threads < 1) throw Error("threads: must be >= 1");
}

Law NodeCalibration::law(const LawOptions& o) const {
  return {p0_dbm.value, exponent.value, o.reference_distance_m, o.min_distance_m};
}

namespace {

SpatialSummary spatial_summary(const CorrelatedFit& fit, std::size_t g, const std::vector<double>& residuals) {
  SpatialSummary s;
  s.semivariogram = fit.semivariograms[g];
  s.variogram = fit.variograms[g];
  s.model = fit.models[g];
  s.effective_readings = fit.effective_readings[g];
  s.residuals = residual_stats(residuals);
  return s;
}

double auto_block_m(double range_m, double path_m) {
  return std::clamp(10.0 * range_m, 1.0, std::max(1.0, path_m / 10.0));
}

Estimate estimate(const CorrelatedFit& fit, const BootstrapResult& blocks, Eigen::Index k) {
  const auto i = static_cast<std::size_t>(k);
  const auto iid = normal_intervals(fit.ols.beta, fit.ols.iid_covariance, 0.95);
  return {fit.ols.beta[k], fit.intervals[i], fit.normal[i], blocks.intervals[i], iid[i]};
}

}  // namespace

Calibration calibrate(const Survey& survey, const CalibrationOptions& o) {
  o.validate();
  Calibration c;
  c.source = survey.source;
  c.readings = survey.readings();
  c.stops = survey.stops;
  c.path_length_m = survey.path_length_m;
  c.options = o;
  CorrelatedFitOptions co;
  co.semivariogram = o.semivariogram;
  co.confidence = o.confidence;
  co.bootstrap_resamples = o.bootstrap_resamples;
  co.threads = o.threads;
  // Every fit uses the same lag range: that of the whole survey.
  std::vector<Vec3> all;
  for (const auto& node : survey.nodes)
    for (const auto& r : node.readings) all.push_back(r.position);
  co.semivariogram.max_lag_m = effective_max_lag_m(all, o.semivariogram);
  for (std::size_t g = 0; g < survey.nodes.size(); ++g) {
    const NodeSurvey& node = survey.nodes[g];
    if (node.readings.size() < kMinReadingsPerNode)
      throw Error("node '" + node.name + "': " + std::to_string(node.readings.size()) + " readings, fewer than " +
                  std::to_string(kMinReadingsPerNode));
    NodeCalibration nc;
    nc.name = node.name;
    nc.position = node.position;
    nc.readings = node.readings.size();
    std::set<std::tuple<double, double, double>> sites;
    nc.min_distance_m = std::numeric_limits<double>::infinity();
    for (const auto& r : node.readings) {
      sites.emplace(r.position.x(), r.position.y(), r.position.z());
      const double d = (r.position - node.position).norm();
      nc.min_distance_m = std::min(nc.min_distance_m, d);
      nc.max_distance_m = std::max(nc.max_distance_m, d);
    }
    nc.sites = sites.size();
    const CorrelatedRegression reg(node_problem(node, o.law), co);
    const CorrelatedFit fit = reg.fit(derive_seed(o.seed, "node:" + node.name));
    nc.residuals_db.assign(fit.ols.residuals.data(), fit.ols.residuals.data() + fit.ols.residuals.size());
    nc.spatial = spatial_summary(fit, 0, nc.residuals_db);
    nc.bootstrap_used = fit.bootstrap_used;
    nc.bootstrap_resamples = fit.bootstrap_resamples;
    nc.bootstrap_draws = fit.bootstrap_draws.empty() ? "" : fit.bootstrap_draws[0];
    BootstrapOptions bo;
    bo.block_m = o.block_m > 0.0 ? o.block_m : auto_block_m(fit.models[0].range_m, survey.path_length_m);
    bo.resamples = o.block_resamples;
    bo.confidence = o.confidence;
    Rng rng(derive_seed(o.seed, "blocks:" + node.name));
    const auto blocks = block_bootstrap(reg.problem(), bo, rng);
    nc.block_m = bo.block_m;
    nc.blocks = blocks.blocks;
    nc.p0_dbm = estimate(fit, blocks, 0);
    nc.exponent = estimate(fit, blocks, 1);
    c.nodes.push_back(std::move(nc));
  }
  // Pooled: one exponent, a P0 per node.
  const CorrelatedRegression reg(pooled_problem(survey, o.law), co);
  const CorrelatedFit fit = reg.fit(derive_seed(o.seed, "pooled"));
  const auto k = static_cast<Eigen::Index>(survey.nodes.size());
  BootstrapOptions bo;
  double median_range = 0.0;
  {
    std::vector<double> ranges;
    for (const auto& v : fit.models) ranges.push_back(v.range_m);
    median_range = quantile(ranges, 0.5);
  }
  bo.block_m = o.block_m > 0.0 ? o.block_m : auto_block_m(median_range, survey.path_length_m);
  bo.resamples = o.block_resamples;
  bo.confidence = o.confidence;
  Rng rng(derive_seed(o.seed, "blocks:pooled"));
  const auto blocks = block_bootstrap(reg.problem(), bo, rng);
  c.pooled.block_m = bo.block_m;
  c.pooled.bootstrap_used = fit.bootstrap_used;
  c.pooled.bootstrap_resamples = fit.bootstrap_resamples;
  c.pooled.bootstrap_draws = fit.bootstrap_draws;
  c.pooled.exponent = estimate(fit, blocks, k);
  Eigen::Index row = 0;
  for (Eigen::Index g = 0; g < k; ++g) {
    c.pooled.p0_dbm.push_back(estimate(fit, blocks, g));
    const auto n = static_cast<Eigen::Index>(survey.nodes[static_cast<std::size_t>(g)].readings.size());
    std::vector<double> r(fit.ols.residuals.data() + row, fit.ols.residuals.data() + row + n);
    row += n;
    c.pooled.nodes.push_back(spatial_summary(fit, static_cast<std::size_t>(g), r));
  }
  const auto& pr = reg.problem();
  c.pooled.pooled.semivariogram = empirical_semivariogram(pr.position, fit.ols.residuals, pr.group, co.semivariogram);
  c.pooled.pooled.variogram = fit_exponential(c.pooled.pooled.semivariogram);
  c.pooled.pooled.model = c.pooled.pooled.variogram.model;
  double neff = 0.0;
  for (const double e : fit.effective_readings) neff += e;
  c.pooled.pooled.effective_readings = neff;
  c.pooled.pooled.residuals =
      residual_stats(std::vector<double>(fit.ols.residuals.data(), fit.ols.residuals.data() + fit.ols.residuals.size()));
  return c;
}

}  // namespace rftaxis::calibrate
