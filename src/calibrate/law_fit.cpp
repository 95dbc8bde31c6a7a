#include "rftaxis/calibrate/law_fit.hpp"

#include <algorithm>
#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

void LawOptions::validate() const {
  if (!(std::isfinite(reference_distance_m) && reference_distance_m > 0.0))
    throw Error("reference_distance_m: must be > 0, got " + std::to_string(reference_distance_m));
  if (!(std::isfinite(min_distance_m) && min_distance_m > 0.0))
    throw Error("min_distance_m: must be > 0, got " + std::to_string(min_distance_m));
}

double law_regressor(double distance_m, const LawOptions& o) {
  return -10.0 * std::log10(std::max(distance_m, o.min_distance_m) / o.reference_distance_m);
}

double Law::predict_dbm(double distance_m) const {
  return p0_dbm - 10.0 * exponent * std::log10(std::max(distance_m, min_distance_m) / reference_distance_m);
}

namespace {

void add_rows(RegressionProblem& pr, const NodeSurvey& node, std::uint32_t group, Eigen::Index& row,
              Eigen::Index intercept_col, Eigen::Index slope_col, const LawOptions& o) {
  for (const Reading& r : node.readings) {
    pr.X(row, intercept_col) = 1.0;
    pr.X(row, slope_col) = law_regressor((r.position - node.position).norm(), o);
    pr.y[row] = r.rssi_dbm;
    pr.position.push_back(r.position);
    pr.group.push_back(group);
    pr.stop.push_back(r.stop);
    pr.path_m.push_back(r.path_m);
    ++row;
  }
}

}  // namespace

RegressionProblem node_problem(const NodeSurvey& node, const LawOptions& o) {
  o.validate();
  RegressionProblem pr;
  const auto n = static_cast<Eigen::Index>(node.readings.size());
  pr.X = Eigen::MatrixXd::Zero(n, 2);
  pr.y.resize(n);
  Eigen::Index row = 0;
  add_rows(pr, node, 0, row, 0, 1, o);
  return pr;
}

RegressionProblem pooled_problem(const Survey& survey, const LawOptions& o) {
  o.validate();
  RegressionProblem pr;
  const auto k = static_cast<Eigen::Index>(survey.nodes.size());
  const auto n = static_cast<Eigen::Index>(survey.readings());
  pr.X = Eigen::MatrixXd::Zero(n, k + 1);
  pr.y.resize(n);
  Eigen::Index row = 0;
  for (Eigen::Index g = 0; g < k; ++g)
    add_rows(pr, survey.nodes[static_cast<std::size_t>(g)], static_cast<std::uint32_t>(g), row, g, k, o);
  return pr;
}

}  // namespace rftaxis::calibrate
