#include "field_figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rftaxis::cli {

void render_line_profile(const radio::Channel& channel, const std::vector<experiment::FieldRow>& rows,
                         std::uint32_t node, const Vec3& start, double smooth_m, const std::filesystem::path& image) {
  plot::Series measured{"packets (measured RSSI)", {}, {}, "points", "pt 7 ps 0.35 lc rgb '#9ecae1'"};
  plot::Series received{"true field with fading", {}, {}, "lines", "lw 1 lc rgb '#3182bd'"};
  plot::Series mean{"large-scale mean (no fading)", {}, {}, "lines", "lw 2 dt 2 lc rgb 'black'"};
  std::vector<double> s_all, y_all;
  for (const auto& r : rows) {
    if (r.node != node) continue;
    const double s = (r.position - start).norm();
    received.x.push_back(s);
    received.y.push_back(r.received_dbm);
    mean.x.push_back(s);
    mean.y.push_back(r.mean_dbm);
    s_all.push_back(s);
    y_all.push_back(r.measured_dbm ? *r.measured_dbm : std::nan(""));
    if (r.measured_dbm) {
      measured.x.push_back(s);
      measured.y.push_back(*r.measured_dbm);
    }
  }
  std::ostringstream label;
  label.precision(2);
  label << std::fixed << "measured, smoothed over " << smooth_m << " m (" << smooth_m / channel.wavelength_m()
        << " lambda)";
  plot::Series smooth{label.str(), s_all, experiment::moving_average(s_all, y_all, smooth_m), "lines",
                      "lw 3 lc rgb '#e6550d'"};
  std::ostringstream title;
  title.precision(1);
  title << std::fixed << "Small-scale fading along a line, node '" << channel.node(node).name
        << "' (lambda = " << channel.wavelength_m() * 100 << " cm)";
  plot::render(plot::XYPlot{title.str(), "distance along the line [m]", "RSSI [dBm]",
                            {measured, received, smooth, mean}, 1400, 600},
               image);
}

void add_world_overlays(const experiment::Scenario& s, plot::Heatmap& map) {
  // The map's outline first: a radio wall drawn over it stays visible.
  for (const auto& b : s.world.map_outline) map.obstacles.push_back({b.from, b.to});
  for (std::size_t i = 0; i < s.channel.walls.size(); ++i) {
    const auto& w = s.channel.walls[i];
    if (i < s.world.wall_blocks.size() && !s.world.wall_blocks[i]) {
      map.partitions.push_back({w.from, w.to});
    } else if (i < s.world.wall_blocks.size()) {
      map.walls.push_back({w.from, w.to});
    }
  }
  for (const auto& n : s.channel.nodes)
    map.markers.push_back({n.position.head<2>(), "node " + n.name, "pt 2 ps 3 lw 3 lc rgb 'red'"});
}

void render_field_heatmap(const experiment::Scenario& s, const radio::Channel& channel,
                          const std::vector<experiment::FieldRow>& rows, const std::vector<std::uint32_t>& nodes,
                          int nx, int ny, double resolution_m, bool fading, const std::filesystem::path& image) {
  plot::Heatmap map;
  map.nx = nx;
  map.ny = ny;
  map.dx = map.dy = resolution_m;
  map.x0 = s.world.bounds_min.x() + resolution_m / 2;
  map.y0 = s.world.bounds_min.y() + resolution_m / 2;
  map.values.assign(static_cast<std::size_t>(nx) * ny, -std::numeric_limits<double>::infinity());
  const std::size_t per_point = nodes.size();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double v = fading ? rows[i].received_dbm : rows[i].mean_dbm;
    double& cell = map.values[i / per_point];
    cell = std::max(cell, v);
  }
  std::string names;
  for (auto n : nodes) names += (names.empty() ? "" : ", ") + channel.node(n).name;
  map.title = std::string(fading ? "Received power with multipath" : "Large-scale received power") +
              (nodes.size() > 1 ? " (strongest of " : " (node ") + names + ")";
  map.cblabel = "RSSI [dBm]";
  add_world_overlays(s, map);
  plot::render(map, image);
}

}  // namespace rftaxis::cli
