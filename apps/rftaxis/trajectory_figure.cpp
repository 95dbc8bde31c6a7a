#include "trajectory_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "field_figures.hpp"
#include "rftaxis/seek/objective.hpp"
#include "simulate_output.hpp"

namespace rftaxis::cli {

plot::Heatmap objective_map(const experiment::Scenario& s, std::uint64_t seed, std::uint64_t index, double res) {
  const auto channel = experiment::episode_channel(s, seed, index);
  const seek::Objective objective = experiment::make_objective(s, channel);
  plot::Heatmap map;
  const Vec3 extent = s.world.bounds_max - s.world.bounds_min;
  map.nx = std::max(1, static_cast<int>(extent.x() / res));
  map.ny = std::max(1, static_cast<int>(extent.y() / res));
  map.dx = map.dy = res;
  map.x0 = s.world.bounds_min.x() + res / 2;
  map.y0 = s.world.bounds_min.y() + res / 2;
  const double z = s.robot.start.z();
  for (int iy = 0; iy < map.ny; ++iy)
    for (int ix = 0; ix < map.nx; ++ix)
      map.values.push_back(seek::large_scale_value(objective, channel, Vec3(map.x0 + ix * res, map.y0 + iy * res, z)));
  map.cblabel = s.objective.kind == experiment::ObjectiveSpec::Kind::kSeek
                    ? "large-scale RSSI of '" + s.objective.nodes[0] + "' [dBm]"
                    : "g = |f1-f2| - |f1+f2| [dB] (minimised)";
  add_world_overlays(s, map);
  return map;
}

void add_trace(plot::Heatmap& map, const experiment::Trace& trace, const std::string& label, const std::string& color,
               bool with_odometry) {
  plot::Series path{label + " path (true)", {}, {}, "lines", "lw 2 lc rgb '" + color + "'"};
  for (const auto& m : trace.moves) {
    path.x.push_back(m.true_position.x());
    path.y.push_back(m.true_position.y());
  }
  map.paths.push_back(path);
  plot::Series iterates{label + " iterates", {}, {}, "points", "pt 7 ps 0.8 lc rgb '" + color + "'"};
  for (const auto& it : trace.iterates) {
    iterates.x.push_back(it.true_position.x());
    iterates.y.push_back(it.true_position.y());
  }
  map.paths.push_back(iterates);
  if (with_odometry && !trace.moves.empty()) {
    plot::Series odo{label + " believed (odometry)", {}, {}, "lines", "lw 1 dt 3 lc rgb '#555555'"};
    const Vec3 origin = trace.moves.front().true_position;
    for (const auto& m : trace.moves) {
      odo.x.push_back(origin.x() + m.odometry.x());
      odo.y.push_back(origin.y() + m.odometry.y());
    }
    map.paths.push_back(odo);
  }
  if (!trace.contacts.empty()) {
    plot::Series bumps{label + " contacts", {}, {}, "points", "pt 1 ps 1.2 lw 2 lc rgb '#ff7f00'"};
    for (const auto& c : trace.contacts) {
      bumps.x.push_back(c.x());
      bumps.y.push_back(c.y());
    }
    map.paths.push_back(bumps);
  }
  // The estimate in black: visible on the map and in the legend whatever the path colour.
  map.markers.push_back({trace.estimate_true.head<2>(), label + " estimate", "pt 6 ps 2.5 lw 3 lc rgb '#000000'"});
}

namespace {

// The search's final belief as the map: log10 P(cell) (floored at 1e-6 of the grid's mean), in the
// frame the robot believed it was in (start pose + odometry), and the cells on the edge of its 90 %
// region as points.
plot::Heatmap belief_map(const experiment::Scenario& s, const locate::Posterior& belief) {
  plot::Heatmap map;
  const world::GridGeometry& g = belief.grid;
  map.nx = g.width;
  map.ny = g.height;
  map.dx = map.dy = g.resolution_m;
  map.x0 = g.origin_m.x() + g.resolution_m / 2;
  map.y0 = g.origin_m.y() + g.resolution_m / 2;
  const double floor = 1e-6 / static_cast<double>(g.size());
  for (const double p : belief.cell_probability) map.values.push_back(std::log10(std::max(p, floor)));
  map.cblabel = "belief: log10 P(node in the cell), believed frame";
  const auto region = belief.region(0.9);
  plot::Series edge{"belief's 90 % region (edge)", {}, {}, "points", "pt 5 ps 0.5 lc rgb '#ffff00'"};
  const auto in = [&](int x, int y) {
    return g.contains({x, y}) && belief.cell_probability[g.linear({x, y})] >= region.threshold;
  };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      if (in(x, y) && (!in(x - 1, y) || !in(x + 1, y) || !in(x, y - 1) || !in(x, y + 1))) {
        const Vec2 c = g.centre_of({x, y});
        edge.x.push_back(c.x());
        edge.y.push_back(c.y());
      }
  map.paths.push_back(edge);
  add_world_overlays(s, map);
  return map;
}

}  // namespace

void render_trajectory(const experiment::Scenario& s, std::uint64_t seed, std::uint64_t index,
                       const experiment::Trace& trace, const experiment::EpisodeResult& r,
                       const std::filesystem::path& image) {
  plot::Heatmap map = trace.belief ? belief_map(s, *trace.belief) : objective_map(s, seed, index, 0.1);
  add_trace(map, trace, algorithm_label(s), "#ffffff", true);
  map.markers.push_back({trace.optimum.head<2>(), "optimum (large-scale)", "pt 4 ps 2.5 lw 3 lc rgb '#ff00ff'"});
  std::ostringstream title;
  title.precision(2);
  title << std::fixed << algorithm_label(s) << ", episode " << index << ": final error " << r.final_error_m
        << " m, path " << r.path_length_m << " m, " << r.packets << " packets, " << r.time_s << " s";
  map.title = title.str();
  plot::render(map, image);
}

std::size_t render_belief_frames(const experiment::Scenario& s, const experiment::Trace& trace,
                                 const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::size_t written = 0;
  for (std::size_t k = 0; k < trace.belief_frames.size() && k < trace.decisions.size(); ++k) {
    const seek::SearchDecision& d = trace.decisions[k];
    plot::Heatmap map = belief_map(s, trace.belief_frames[k]);
    plot::Series path{"path so far (true)", {}, {}, "lines", "lw 2 lc rgb '#ffffff'"};
    double travelled = 0.0;
    for (std::size_t i = 0; i < trace.moves.size(); ++i) {
      if (i > 0) travelled += (trace.moves[i].true_position - trace.moves[i - 1].true_position).norm();
      if (travelled > d.path_m + 1e-9) break;
      path.x.push_back(trace.moves[i].true_position.x());
      path.y.push_back(trace.moves[i].true_position.y());
    }
    map.paths.push_back(path);
    map.markers.push_back({d.position_m, "robot (believed)", "pt 7 ps 1.5 lc rgb '#ffffff'"});
    map.markers.push_back({d.goal_m, "goal (" + d.kind + ")", "pt 6 ps 2 lw 2 lc rgb '#000000'"});
    char title[160];
    std::snprintf(title, sizeof title, "decision %zu at %.1f m: %s, P(here) %.2f, P(c*) %.2f", k, d.path_m, d.kind.c_str(),
                  d.p_here, d.p_best);
    map.title = title;
    char name[32];
    std::snprintf(name, sizeof name, "belief_%04zu.png", k);
    plot::render(map, dir / name);
    ++written;
  }
  return written;
}

}  // namespace rftaxis::cli
