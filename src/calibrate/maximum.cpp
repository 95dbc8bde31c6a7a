#include "rftaxis/calibrate/maximum.hpp"

#include <algorithm>
#include <cmath>

#include "rftaxis/calibrate/correlated_fit.hpp"
#include "rftaxis/radio/antenna.hpp"

namespace rftaxis::calibrate {

double pattern_regressor(const Vec3& offset) { return radio::ElevationPattern{1.0}.gain_db(offset); }

PatternLaw fit_pattern_law(const Survey& survey, const LawOptions& lo) {
  const RegressionProblem plain = pooled_problem(survey, lo);  // [node indicators, law regressor]
  const auto k = static_cast<Eigen::Index>(survey.nodes.size());
  std::vector<Eigen::Index> row_of_node;  // first row of each node in pooled_problem's order
  Eigen::Index row = 0;
  for (const auto& node : survey.nodes) row_of_node.push_back(row), row += static_cast<Eigen::Index>(node.readings.size());
  std::vector<bool> free(survey.nodes.size(), true);  // q fitted (true) or held at 0
  for (;;) {
    std::vector<std::size_t> fitted;
    for (std::size_t g = 0; g < free.size(); ++g)
      if (free[g]) fitted.push_back(g);
    Eigen::MatrixXd X = Eigen::MatrixXd::Zero(plain.X.rows(), k + 1 + static_cast<Eigen::Index>(fitted.size()));
    X.leftCols(k + 1) = plain.X;
    for (std::size_t c = 0; c < fitted.size(); ++c) {
      const NodeSurvey& node = survey.nodes[fitted[c]];
      for (std::size_t r = 0; r < node.readings.size(); ++r)
        X(row_of_node[fitted[c]] + static_cast<Eigen::Index>(r), k + 1 + static_cast<Eigen::Index>(c)) =
            pattern_regressor(node.readings[r].position - node.position);
    }
    const OlsResult fit = ols(X, plain.y);
    bool negative = false;
    for (std::size_t c = 0; c < fitted.size(); ++c)
      if (fit.beta[k + 1 + static_cast<Eigen::Index>(c)] < 0.0) free[fitted[c]] = false, negative = true;
    if (negative) continue;  // refit with those nodes isotropic (at most one pass per node)
    PatternLaw law;
    law.exponent = fit.beta[k];
    law.q.assign(survey.nodes.size(), 0.0);
    for (std::size_t c = 0; c < fitted.size(); ++c) law.q[fitted[c]] = fit.beta[k + 1 + static_cast<Eigen::Index>(c)];
    for (std::size_t g = 0; g < survey.nodes.size(); ++g) {
      const NodeSurvey& node = survey.nodes[g];
      law.p0_dbm.push_back(fit.beta[static_cast<Eigen::Index>(g)]);
      double height = 0.0;
      for (const auto& r : node.readings) height += node.position.z() - r.position.z();
      law.height_m.push_back(node.readings.empty() ? 0.0 : height / static_cast<double>(node.readings.size()));
    }
    law.residual_sd_db = std::sqrt(fit.residuals.squaredNorm() / static_cast<double>(fit.residuals.size()));
    return law;
  }
}

std::vector<MaximumAnalysis> where_is_the_maximum(const Calibration& c, const Survey& survey, const MaximumOptions& mo) {
  std::vector<MaximumAnalysis> out;
  const auto& lo = c.options.law;
  for (std::size_t g = 0; g < survey.nodes.size(); ++g) {
    const NodeSurvey& node = survey.nodes[g];
    const NodeCalibration& nc = c.nodes.at(g);
    MaximumAnalysis a;
    a.node = node.name;
    // The strongest readings and their horizontal distances.
    std::vector<std::pair<double, double>> by_rssi;  // (rssi, horizontal distance)
    double height = 0.0;
    a.closest_pass_m = std::numeric_limits<double>::infinity();
    for (const auto& r : node.readings) {
      const double dh = (r.position - node.position).head<2>().norm();
      by_rssi.emplace_back(r.rssi_dbm, dh);
      a.closest_pass_m = std::min(a.closest_pass_m, dh);
      height += node.position.z() - r.position.z();
    }
    a.height_m = height / static_cast<double>(node.readings.size());
    std::sort(by_rssi.begin(), by_rssi.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    a.top_readings = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(mo.top_fraction * static_cast<double>(by_rssi.size()))));
    std::vector<double> top;
    for (std::size_t k = 0; k < a.top_readings; ++k) top.push_back(by_rssi[k].second);
    a.top_distance_min_m = *std::min_element(top.begin(), top.end());
    a.top_distance_max_m = *std::max_element(top.begin(), top.end());
    a.top_distance_median_m = quantile(top, 0.5);
    // The law with an elevation pattern: columns [1, -10 log10(d/d0), 10 log10(cos psi)].
    RegressionProblem pr = node_problem(node, lo);
    pr.X.conservativeResize(Eigen::NoChange, 3);
    for (std::size_t k = 0; k < node.readings.size(); ++k) {
      pr.X(static_cast<Eigen::Index>(k), 2) = pattern_regressor(node.readings[k].position - node.position);
    }
    CorrelatedFitOptions co;
    co.semivariogram = c.options.semivariogram;
    co.confidence = c.options.confidence;
    co.bootstrap_resamples = c.options.bootstrap_resamples;
    co.threads = c.options.threads;
    const CorrelatedRegression reg(pr, co);
    const CorrelatedFit fit = reg.fit(derive_seed(c.options.seed, "pattern:" + node.name));
    const auto iid = normal_intervals(fit.ols.beta, fit.ols.iid_covariance, 0.95);
    auto est = [&](Eigen::Index k) {
      const auto i = static_cast<std::size_t>(k);
      return Estimate{fit.ols.beta[k], fit.intervals[i], fit.normal[i], {}, iid[i]};
    };
    a.p0_dbm = est(0), a.exponent = est(1), a.pattern_q = est(2);
    auto ring = [&](double q) { return q > 0 && a.exponent.value > 0 ? std::abs(a.height_m) * std::sqrt(q / a.exponent.value) : 0.0; };
    a.ring_radius_m = ring(a.pattern_q.value);
    a.ring_radius_interval = {ring(a.pattern_q.interval.lo), ring(a.pattern_q.interval.hi)};
    a.pattern_residual_sd_db = std::sqrt(fit.ols.residuals.squaredNorm() / static_cast<double>(fit.ols.residuals.size()));
    double ss = 0;
    for (const double r : nc.residuals_db) ss += r * r;
    a.law_residual_sd_db = std::sqrt(ss / static_cast<double>(nc.residuals_db.size()));
    // The plain law's residuals by elevation angle.
    const auto nb = static_cast<std::size_t>(std::ceil(90.0 / mo.elevation_bin_deg));
    std::vector<double> sum(nb, 0.0);
    std::vector<std::size_t> count(nb, 0);
    for (std::size_t k = 0; k < node.readings.size(); ++k) {
      const Vec3 d = node.position - node.readings[k].position;
      const double psi = std::atan2(std::abs(d.z()), d.head<2>().norm()) * 180.0 / 3.14159265358979323846;
      const auto b = std::min(nb - 1, static_cast<std::size_t>(psi / mo.elevation_bin_deg));
      sum[b] += nc.residuals_db[k], ++count[b];
    }
    for (std::size_t b = 0; b < nb; ++b)
      if (count[b]) a.by_elevation.push_back({(static_cast<double>(b) + 0.5) * mo.elevation_bin_deg, sum[b] / static_cast<double>(count[b]), count[b]});
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace rftaxis::calibrate
