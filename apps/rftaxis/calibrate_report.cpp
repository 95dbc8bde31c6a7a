#include "calibrate_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rftaxis/plot/figure.hpp"
#include "simulate_output.hpp"

namespace rftaxis::cli {
namespace {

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
