#include "rftaxis/calibrate/survey.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "rftaxis/core/error.hpp"

namespace rftaxis::calibrate {

std::size_t Survey::readings() const {
  std::size_t n = 0;
  for (const auto& node : nodes) n += node.readings.size();
  return n;
}

double node_distance_m(const NodeSurvey& node, const Reading& r, double min_distance_m) {
  return std::max((r.position - node.position).norm(), min_distance_m);
}

Survey make_survey(const std::vector<RawReading>& rows, bool has_time, const std::vector<std::string>& names,
                   const std::vector<Vec3>& positions, const std::string& source) {
  if (names.size() != positions.size()) throw Error("make_survey: one position per node name is needed");
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (has_time)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rows[a].time_s < rows[b].time_s; });
  Survey s;
  s.source = source;
  for (std::size_t i = 0; i < names.size(); ++i) s.nodes.push_back({names[i], positions[i], {}});
  // A new stop starts where the position changes, or (with times) the time stamp does.
  std::uint64_t stop = 0;
  double path = 0.0;
  const RawReading* previous = nullptr;
  for (const std::size_t i : order) {
    const RawReading& r = rows[i];
    if (r.node >= names.size()) throw Error("make_survey: node index out of range");
    if (previous) {
      const bool moved = r.position != previous->position;
      if (moved || (has_time && r.time_s != previous->time_s)) {
        ++stop;
        path += (r.position - previous->position).head<2>().norm();
      }
    }
    s.nodes[r.node].readings.push_back({r.position, r.rssi_dbm, stop, path, r.line});
    previous = &r;
  }
  s.stops = rows.empty() ? 0 : static_cast<std::size_t>(stop) + 1;
  s.path_length_m = path;
  return s;
}

Survey make_survey(const io::SurveyCsv& csv, const std::vector<io::NodePosition>& positions,
                   const std::string& positions_source, std::size_t min_readings) {
  const auto counts = csv.readings_per_node();
  std::vector<int> first_line(csv.nodes.size(), 0);
  for (const auto& r : csv.rows)
    if (first_line[r.node] == 0) first_line[r.node] = r.line;
  // Survey node -> index in `positions`.
  std::vector<std::uint32_t> to_position(csv.nodes.size(), 0);
  for (std::size_t i = 0; i < csv.nodes.size(); ++i) {
    bool found = false;
    for (std::size_t j = 0; j < positions.size(); ++j)
      if (positions[j].name == csv.nodes[i]) to_position[i] = static_cast<std::uint32_t>(j), found = true;
    if (!found)
      throw ConfigError(csv.file, first_line[i], "node",
                        "node '" + csv.nodes[i] + "' has no position (give --node " + csv.nodes[i] +
                            "=X,Y[,Z], a --nodes CSV or a scenario that names it)");
  }
  for (const auto& p : positions) {
    std::size_t n = 0;
    int line = 0;
    for (std::size_t i = 0; i < csv.nodes.size(); ++i)
      if (csv.nodes[i] == p.name) n = counts[i], line = first_line[i];
    if (n == 0)
      throw ConfigError(positions_source, p.line, "node", "node '" + p.name + "' has no readings in " + csv.file);
    if (n < min_readings)
      throw ConfigError(csv.file, line, "node",
                        "node '" + p.name + "' has " + std::to_string(n) + " readings, fewer than the minimum " +
                            std::to_string(min_readings));
  }
  std::vector<RawReading> rows;
  rows.reserve(csv.rows.size());
  for (const auto& r : csv.rows) rows.push_back({r.position, to_position[r.node], r.rssi_dbm, r.time_s, r.line});
  std::vector<std::string> names;
  std::vector<Vec3> where;
  for (const auto& p : positions) names.push_back(p.name), where.push_back(p.position);
  return make_survey(rows, csv.has_time, names, where, csv.file);
}

}  // namespace rftaxis::calibrate
