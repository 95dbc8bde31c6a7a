#include "calibrate_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rftaxis/plot/figure.hpp"
#include "simulate_output.hpp"

namespace rftaxis::cli {
namespace {

nlohmann::json interval_json(const calibrate::Interval& i) { return {finite_or_null(i.lo), finite_or_null(i.hi)}; }

nlohmann::json estimate_json(const calibrate::Estimate& e) {
  return {{"value", e.value},
          {"interval", interval_json(e.interval)},
          {"normal", interval_json(e.normal)},
          {"path_blocks", interval_json(e.path_blocks)},
          {"ols_iid", interval_json(e.ols_iid)}};
}

nlohmann::json spatial_json(const calibrate::SpatialSummary& s) {
  const auto& m = s.model;
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : s.semivariogram) bins.push_back({{"lag_m", b.lag_m}, {"gamma_db2", b.gamma_db2}, {"pairs", b.pairs}});
  const auto& r = s.residuals;
  const auto& raw = s.variogram.model;
  return {{"shadowing_sigma_db", m.sigma_db()},
          {"correlation_m", m.range_m},
          {"nugget_sd_db", m.nugget_sd_db()},
          {"variogram_fit",
           {{"raw", {{"shadowing_sigma_db", raw.sigma_db()}, {"correlation_m", raw.range_m}, {"nugget_sd_db", raw.nugget_sd_db()}}},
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
            {"quantiles_db", {{"p01", r.p01_db}, {"p05", r.p05_db}, {"p50", r.p50_db}, {"p95", r.p95_db}, {"p99", r.p99_db}}}}}};
}

std::string fmt(double v, const char* f = "%.2f") {
  if (!std::isfinite(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string interval_text(const calibrate::Interval& i, const char* f) {
  std::string out = "[";
  out += fmt(i.lo, f);
  out += ", ";
  out += fmt(i.hi, f);
  out += "]";
  return out;
}

}  // namespace

nlohmann::json calibration_json(const calibrate::Calibration& c) {
  const auto& o = c.options;
  nlohmann::json j;
  j["survey"] = {{"source", c.source}, {"readings", c.readings}, {"stops", c.stops}, {"path_length_m", c.path_length_m}};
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
                     {"bootstrap_used", n.bootstrap_used}});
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
                 {"bootstrap_used", c.pooled.bootstrap_used}};
  return j;
}

nlohmann::json held_out_json(const std::vector<calibrate::HeldOutRow>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows)
    a.push_back({{"node", r.node},
                 {"readings", r.readings},
                 {"law", {{"rmse_db", r.law_rmse_db}, {"median_abs_db", r.law_median_abs_db}}},
                 {"law_kriging", {{"rmse_db", r.kriged_rmse_db}, {"median_abs_db", r.kriged_median_abs_db}}},
                 {"law_global_kriging", r.global_rmse_db < 0 ? nlohmann::json(nullptr)
                                                           : nlohmann::json{{"rmse_db", r.global_rmse_db}, {"median_abs_db", r.global_median_abs_db}}},
                 {"mean_posterior_sd_db", r.mean_posterior_sd_db},
                 {"z_sd", r.z_sd}});
  return a;
}

void print_calibration_table(std::ostream& out, const calibrate::Calibration& c) {
  const int pct = static_cast<int>(std::lround(100 * c.options.confidence));
  out << "## Per node (d0 = " << fmt(c.options.law.reference_distance_m, "%.2g") << " m; " << pct
      << " % intervals: parametric bootstrap-t)\n\n"
      << "| node | readings | distance [m] | P0 [dBm] | P0 interval | n | n interval | n path-block | n OLS iid | "
         "sigma [dB] | d_c [m] | nugget [dB] | eff. readings | skew | ex. kurt. |\n"
         "|---|---:|---|---:|---|---:|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& n : c.nodes) {
    const auto& m = n.spatial.model;
    out << "| " << n.name << " | " << n.readings << " | " << fmt(n.min_distance_m) << "-" << fmt(n.max_distance_m)
        << " | " << fmt(n.p0_dbm.value) << " | " << interval_text(n.p0_dbm.interval, "%.1f") << " | "
        << fmt(n.exponent.value) << " | " << interval_text(n.exponent.interval, "%.2f") << " | "
        << interval_text(n.exponent.path_blocks, "%.2f") << " | " << interval_text(n.exponent.ols_iid, "%.2f") << " | "
        << fmt(m.sigma_db()) << " | " << fmt(m.range_m) << (n.spatial.variogram.message.empty() ? "" : " *") << " | "
        << fmt(m.nugget_sd_db()) << " | " << fmt(n.spatial.effective_readings, "%.1f") << " | "
        << fmt(n.spatial.residuals.skewness) << " | " << fmt(n.spatial.residuals.excess_kurtosis) << " |\n";
  }
  const auto& pm = c.pooled.pooled.model;
  out << "\n## Pooled (one exponent)\n\n"
      << "n = " << fmt(c.pooled.exponent.value, "%.3f") << " " << interval_text(c.pooled.exponent.interval, "%.3f")
      << " (path-block " << interval_text(c.pooled.exponent.path_blocks, "%.3f") << ", OLS iid "
      << interval_text(c.pooled.exponent.ols_iid, "%.3f") << "); pooled semivariogram: sigma " << fmt(pm.sigma_db())
      << " dB, d_c " << fmt(pm.range_m) << " m, nugget " << fmt(pm.nugget_sd_db()) << " dB; residual sd "
      << fmt(c.pooled.pooled.residuals.sd_db) << " dB, skew " << fmt(c.pooled.pooled.residuals.skewness)
      << ", excess kurtosis " << fmt(c.pooled.pooled.residuals.excess_kurtosis) << "\n\n"
      << "| node | P0 [dBm] | P0 interval |\n|---|---:|---|\n";
  for (std::size_t i = 0; i < c.nodes.size(); ++i)
    out << "| " << c.nodes[i].name << " | " << fmt(c.pooled.p0_dbm[i].value) << " | "
        << interval_text(c.pooled.p0_dbm[i].interval, "%.1f") << " |\n";
  bool note = false;
  for (const auto& n : c.nodes) note = note || !n.spatial.variogram.message.empty();
  if (note) {
    out << "\n";
    for (const auto& n : c.nodes)
      if (!n.spatial.variogram.message.empty()) out << "* " << n.name << ": " << n.spatial.variogram.message << "\n";
  }
}

void print_held_out_table(std::ostream& out, const std::vector<calibrate::HeldOutRow>& rows) {
  const bool global = !rows.empty() && rows.front().global_rmse_db >= 0;
  out << "| node | readings | law RMSE [dB] | law median abs [dB] | law + kriging RMSE [dB] | law + kriging median abs [dB] | "
      << (global ? "global kriging RMSE [dB] | global median abs [dB] | " : "")
      << "mean posterior sd [dB] | z sd |\n|---|---:|---:|---:|---:|---:|" << (global ? "---:|---:|" : "") << "---:|---:|\n";
  for (const auto& r : rows) {
    out << "| " << r.node << " | " << r.readings << " | " << fmt(r.law_rmse_db) << " | " << fmt(r.law_median_abs_db)
        << " | " << fmt(r.kriged_rmse_db) << " | " << fmt(r.kriged_median_abs_db) << " | ";
    if (global) out << fmt(r.global_rmse_db) << " | " << fmt(r.global_median_abs_db) << " | ";
    out << fmt(r.mean_posterior_sd_db) << " | " << fmt(r.z_sd) << " |\n";
  }
}

nlohmann::json maximum_json(const std::vector<calibrate::MaximumAnalysis>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : r.by_elevation)
      bins.push_back({{"elevation_deg", b.elevation_deg}, {"mean_residual_db", b.mean_residual_db}, {"readings", b.readings}});
    a.push_back({{"node", r.node},
                 {"top_readings", r.top_readings},
                 {"top_distance_m", {{"min", r.top_distance_min_m}, {"median", r.top_distance_median_m}, {"max", r.top_distance_max_m}}},
                 {"closest_pass_m", r.closest_pass_m},
                 {"height_m", r.height_m},
                 {"with_pattern", {{"p0_dbm", estimate_json(r.p0_dbm)}, {"exponent", estimate_json(r.exponent)}, {"q", estimate_json(r.pattern_q)}}},
                 {"ring_radius_m", r.ring_radius_m},
                 {"ring_radius_interval_m", interval_json(r.ring_radius_interval)},
                 {"residual_sd_db", {{"law", r.law_residual_sd_db}, {"law_with_pattern", r.pattern_residual_sd_db}}},
                 {"residual_by_elevation", bins}});
  }
  return a;
}

void print_maximum_table(std::ostream& out, const std::vector<calibrate::MaximumAnalysis>& rows) {
  out << "| node | height above the tag [m] | closest pass [m] | strongest 1 %: distance min / median / max [m] | q (pattern) | "
         "q interval | n with pattern | ring radius h sqrt(q/n) [m] | ring interval [m] | residual sd: law / with pattern [dB] |\n"
         "|---|---:|---:|---|---:|---|---:|---:|---|---|\n";
  for (const auto& r : rows)
    out << "| " << r.node << " | " << fmt(r.height_m) << " | " << fmt(r.closest_pass_m) << " | " << fmt(r.top_distance_min_m)
        << " / " << fmt(r.top_distance_median_m) << " / " << fmt(r.top_distance_max_m) << " | " << fmt(r.pattern_q.value) << " | "
        << interval_text(r.pattern_q.interval, "%.2f") << " | " << fmt(r.exponent.value) << " | " << fmt(r.ring_radius_m) << " | "
        << interval_text(r.ring_radius_interval, "%.2f") << " | " << fmt(r.law_residual_sd_db) << " / "
        << fmt(r.pattern_residual_sd_db) << " |\n";
}

void render_elevation_figure(const std::vector<calibrate::MaximumAnalysis>& rows, const std::filesystem::path& dir) {
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  std::vector<plot::Series> series;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const std::string c = colours[i % 8];
    plot::Series pts{r.node + " (q " + fmt(r.pattern_q.value, "%.1f") + ")", {}, {}, "linespoints", "pt 7 ps 1 lw 1 lc rgb '" + c + "'"};
    double mean = 0, w = 0;
    for (const auto& b : r.by_elevation) {
      if (b.readings < 20) continue;
      pts.x.push_back(b.elevation_deg), pts.y.push_back(b.mean_residual_db);
      mean += b.mean_residual_db * static_cast<double>(b.readings), w += static_cast<double>(b.readings);
    }
    // The pattern 10 q log10(cos psi), shifted to the same weighted mean over the bins drawn.
    plot::Series curve{"", {}, {}, "lines", "dt 2 lw 2 lc rgb '" + c + "'"};
    double cmean = 0;
    for (const auto& b : r.by_elevation)
      if (b.readings >= 20) cmean += 10 * r.pattern_q.value * std::log10(std::cos(b.elevation_deg * M_PI / 180)) * static_cast<double>(b.readings);
    const double shift = w > 0 ? (mean - cmean) / w : 0.0;
    for (int k = 0; k <= 80; ++k) {
      const double psi = k;
      curve.x.push_back(psi), curve.y.push_back(10 * r.pattern_q.value * std::log10(std::cos(psi * M_PI / 180)) + shift);
    }
    series.push_back(pts);
    series.push_back(curve);
  }
  plot::render(plot::XYPlot{"Residual of the log-distance law by elevation of the anchor (dashed: 10 q log10 cos psi)",
                            "elevation of the anchor seen from the tag [deg]", "mean residual [dB]", series, 1300, 700,
                            {"set xrange [0:80]", "set yrange [-15:10]"}},
               dir / "elevation.png");
}

void render_calibration_figures(const calibrate::Calibration& c, const calibrate::Survey& survey,
                                const experiment::Scenario* scenario, const std::filesystem::path& dir) {
  const auto& lo = c.options.law;
  const double z = calibrate::normal_quantile(0.5 + 0.5 * c.options.confidence);
  std::vector<plot::Series> outline;
  if (scenario) {
    std::vector<world::Barrier> all = scenario->world.map_outline;
    all.insert(all.end(), scenario->world.barriers.begin(), scenario->world.barriers.end());
    plot::Series walls{"", {}, {}, "lines", "lw 1.5 lc rgb '#333333'"};
    for (const auto& b : all) {
      walls.x.insert(walls.x.end(), {b.from.x(), b.to.x(), std::nan("")});
      walls.y.insert(walls.y.end(), {b.from.y(), b.to.y(), std::nan("")});
    }
    outline.push_back(walls);
  }
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const auto& n = c.nodes[i];
    const auto& node = survey.nodes[i];
    // RSSI vs distance (log axis), the fit, its confidence band (sandwich) and the prediction band.
    plot::Series pts{"readings", {}, {}, "points", "pt 7 ps 0.3 lc rgb '#9ecae1'"};
    for (const auto& r : node.readings) {
      pts.x.push_back(std::max((r.position - node.position).norm(), lo.min_distance_m));
      pts.y.push_back(r.rssi_dbm);
    }
    const calibrate::Law law = n.law(lo);
    const auto& m = n.spatial.model;
    const double half_pred = z * std::sqrt(m.nugget_db2 + m.partial_sill_db2);
    const double sp0 = (n.p0_dbm.normal.hi - n.p0_dbm.normal.lo) / (2 * z), sn = (n.exponent.normal.hi - n.exponent.normal.lo) / (2 * z);
    plot::Series fit{"fit: P0 " + fmt(n.p0_dbm.value) + " dBm, n " + fmt(n.exponent.value), {}, {}, "lines", "lw 3 lc rgb '#d62728'"};
    plot::Series band{"parameter band (sd of P0 and n, no covariance)", {}, {}, "filledcurves", "fs transparent solid 0.25 lc rgb '#d62728'"};
    plot::Series pred_hi{"+-" + fmt(z, "%.2f") + " sd of the residual", {}, {}, "lines", "dt 2 lw 1.5 lc rgb '#555555'"};
    plot::Series pred_lo{"", {}, {}, "lines", "dt 2 lw 1.5 lc rgb '#555555'"};
    const double d_lo = std::max(n.min_distance_m, lo.min_distance_m), d_hi = n.max_distance_m;
    for (int k = 0; k <= 100; ++k) {
      const double d = d_lo * std::pow(d_hi / d_lo, k / 100.0);
      const double x = calibrate::law_regressor(d, lo), y = law.predict_dbm(d);
      const double half = z * std::sqrt(sp0 * sp0 + x * x * sn * sn);
      fit.x.push_back(d), fit.y.push_back(y);
      band.x.push_back(d), band.y.push_back(y - half), band.z.push_back(y + half);
      pred_hi.x.push_back(d), pred_hi.y.push_back(y + half_pred);
      pred_lo.x.push_back(d), pred_lo.y.push_back(y - half_pred);
    }
    plot::XYPlot lp{"RSSI vs distance, node " + n.name, "distance to the node [m] (log scale)", "RSSI [dBm]",
                    {pts, band, fit, pred_hi, pred_lo}, 1200, 700, {"set logscale x"}};
    plot::render(lp, dir / ("law_" + n.name + ".png"));
    // Semivariogram and its model.
    plot::Series emp{"empirical (Matheron)", {}, {}, "points", "pt 7 ps 1.2 lc rgb '#1f77b4'"};
    double hmax = 0.0;
    for (const auto& b : n.spatial.semivariogram) emp.x.push_back(b.lag_m), emp.y.push_back(b.gamma_db2), hmax = std::max(hmax, b.lag_m);
    plot::Series model{"exponential + nugget: sigma " + fmt(m.sigma_db()) + " dB, d_c " + fmt(m.range_m) + " m, nugget " +
                           fmt(m.nugget_sd_db()) + " dB",
                       {}, {}, "lines", "lw 3 lc rgb '#d62728'"};
    for (int k = 1; k <= 200; ++k) model.x.push_back(hmax * k / 200.0), model.y.push_back(m.gamma_db2(hmax * k / 200.0));
    plot::render(plot::XYPlot{"Semivariogram of the residuals, node " + n.name, "lag [m]", "gamma [dB^2]", {emp, model}, 1200, 600,
                              {"set yrange [0:*]"}},
                 dir / ("semivariogram_" + n.name + ".png"));
    // Residual map.
    plot::Series res{"", {}, {}, "points", "pt 7 ps 0.5 lc palette"};
    for (std::size_t k = 0; k < node.readings.size(); ++k) {
      res.x.push_back(node.readings[k].position.x());
      res.y.push_back(node.readings[k].position.y());
      res.z.push_back(n.residuals_db[k]);
    }
    const double lim = std::ceil(2.5 * std::max(n.spatial.residuals.sd_db, 1.0));
    std::vector<plot::Series> map = outline;
    map.push_back(res);
    map.push_back({"node " + n.name, {n.position.x()}, {n.position.y()}, "points", "pt 2 ps 3 lw 3 lc rgb 'black'"});
    plot::render(plot::XYPlot{"Residuals of the law, node " + n.name + " (RSSI - fit)", "x [m]", "y [m]", map, 1100, 850,
                              {"set size ratio -1", "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')",
                               "set cbrange [" + fmt(-lim, "%.0f") + ":" + fmt(lim, "%.0f") + "]", "set cblabel 'residual [dB]'"}},
                 dir / ("residuals_" + n.name + ".png"));
  }
  // Every node's semivariogram on one figure, and the pooled one.
  std::vector<plot::Series> all;
  const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};
  for (std::size_t i = 0; i < c.pooled.nodes.size(); ++i) {
    const auto& s = c.pooled.nodes[i];
    plot::Series e{c.nodes[i].name, {}, {}, "linespoints", std::string("pt 7 ps 0.8 lw 1 lc rgb '") + colours[i % 8] + "'"};
    for (const auto& b : s.semivariogram) e.x.push_back(b.lag_m), e.y.push_back(b.gamma_db2);
    all.push_back(e);
  }
  const auto& pm = c.pooled.pooled.model;
  plot::Series pe{"pooled", {}, {}, "points", "pt 5 ps 1.3 lc rgb 'black'"};
  double hmax = 0.0;
  for (const auto& b : c.pooled.pooled.semivariogram) pe.x.push_back(b.lag_m), pe.y.push_back(b.gamma_db2), hmax = std::max(hmax, b.lag_m);
  plot::Series pmod{"pooled model: sigma " + fmt(pm.sigma_db()) + " dB, d_c " + fmt(pm.range_m) + " m, nugget " + fmt(pm.nugget_sd_db()) + " dB",
                    {}, {}, "lines", "lw 3 lc rgb 'black'"};
  for (int k = 1; k <= 200; ++k) pmod.x.push_back(hmax * k / 200.0), pmod.y.push_back(pm.gamma_db2(hmax * k / 200.0));
  all.push_back(pe);
  all.push_back(pmod);
  plot::render(plot::XYPlot{"Semivariograms of the pooled fit's residuals", "lag [m]", "gamma [dB^2]", all, 1300, 700, {"set yrange [0:*]"}},
               dir / "semivariogram_pooled.png");
}

}  // namespace rftaxis::cli
