#include "rftaxis/calibrate/held_out.hpp"

#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

radio::LocalKriging residual_kriging(const NodeCalibration& node, const NodeSurvey& training,
                                     const radio::KrigingOptions& kriging) {
  std::vector<Vec3> where;
  for (const auto& r : training.readings) where.push_back(r.position);
  const auto& m = node.spatial.model;
  return radio::LocalKriging(where, node.residuals_db, {m.sigma_db(), m.range_m, m.nugget_sd_db()}, kriging);
}

std::vector<HeldOutRow> held_out_prediction(const Calibration& c, const Survey& training, const Survey& test,
                                            const radio::KrigingOptions& kriging, bool global) {
  std::vector<HeldOutRow> out;
  for (std::size_t i = 0; i < c.nodes.size(); ++i) {
    const NodeCalibration& nc = c.nodes[i];
    const NodeSurvey* t = nullptr;
    for (const auto& n : test.nodes)
      if (n.name == nc.name) t = &n;
    if (t == nullptr || t->readings.empty()) continue;
    if (training.nodes.at(i).name != nc.name) throw Error("held_out_prediction: training survey does not match the calibration");
    const Law law = nc.law(c.options.law);
    const auto krig = residual_kriging(nc, training.nodes[i], kriging);
    const double tau2 = std::pow(nc.spatial.model.nugget_sd_db(), 2);
    HeldOutRow row;
    row.node = nc.name;
    row.readings = t->readings.size();
    double se_law = 0, se_krig = 0, sd_sum = 0, z2 = 0;
    for (const auto& r : t->readings) {
      const double base = law.predict_dbm((r.position - nc.position).norm());
      const auto k = krig.predict(r.position);
      const double e_law = r.rssi_dbm - base, e_krig = r.rssi_dbm - base - k.mean_db;
      row.law_error_db.push_back(e_law);
      row.kriged_error_db.push_back(e_krig);
      se_law += e_law * e_law, se_krig += e_krig * e_krig, sd_sum += k.sd_db;
      z2 += e_krig * e_krig / (k.sd_db * k.sd_db + tau2);
    }
    const double n = static_cast<double>(row.readings);
    row.law_rmse_db = std::sqrt(se_law / n);
    row.kriged_rmse_db = std::sqrt(se_krig / n);
    row.mean_posterior_sd_db = sd_sum / n;
    row.z_sd = std::sqrt(z2 / n);
    auto median_abs = [](std::vector<double> e) {
      for (auto& v : e) v = std::abs(v);
      return quantile(e, 0.5);
    };
    row.law_median_abs_db = median_abs(row.law_error_db);
    row.kriged_median_abs_db = median_abs(row.kriged_error_db);
    if (global) {
      std::vector<Vec3> at;
      for (const auto& r : t->readings) at.push_back(r.position);
      const auto g = krig.predict_global(at);
      std::vector<double> e;
      double se = 0;
      for (std::size_t k = 0; k < at.size(); ++k) {
        e.push_back(t->readings[k].rssi_dbm - law.predict_dbm((at[k] - nc.position).norm()) - g[k].mean_db);
        se += e.back() * e.back();
      }
      row.global_rmse_db = std::sqrt(se / n);
      row.global_median_abs_db = median_abs(e);
    }
    out.push_back(std::move(row));
  }
  return out;
}

}  // namespace rftaxis::calibrate
