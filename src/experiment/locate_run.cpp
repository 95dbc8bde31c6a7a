#include "rftaxis/experiment/locate_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "rftaxis/calibrate/survey.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/radio/measurement.hpp"
#include "rftaxis/world/grid_edges.hpp"

namespace rftaxis::experiment {

LocateFloor locate_floor(const Scenario& s) {
  LocateFloor f;
  f.source = s.source;
  f.min_m = s.world.bounds_min.head<2>();
  f.max_m = s.world.bounds_max.head<2>();
  // The scenario's own walls come first in channel.walls (one per world.walls entry); the map's follow.
  const std::size_t explicit_walls = s.world.wall_blocks.size();
  for (std::size_t i = 0; i < explicit_walls && i < s.channel.walls.size(); ++i)
    f.walls.push_back({s.channel.walls[i].from, s.channel.walls[i].to, 2});
  if (s.world.map_grid) {
    const world::GridGeometry& g = s.world.map_grid->geometry;
    const Vec2 lo = g.origin_m, hi = g.max_m();
    constexpr double kSlack = 1e-9;
    if (lo.x() > f.min_m.x() + kSlack || lo.y() > f.min_m.y() + kSlack || hi.x() < f.max_m.x() - kSlack ||
        hi.y() < f.max_m.y() - kSlack) {
      std::ostringstream os;
      os << "the map covers [" << lo.x() << ", " << hi.x() << "] x [" << lo.y() << ", " << hi.y()
         << "] m, not all of world.bounds [" << f.min_m.x() << ", " << f.max_m.x() << "] x [" << f.min_m.y() << ", "
         << f.max_m.y() << "] m: a belief needs the floor plan wherever the node may be";
      throw ConfigError(s.source, 0, "world.map", os.str());
    }
    for (const auto& e : world::wall_edges(*s.world.map_grid)) f.walls.push_back({e.from, e.to, 1});
  }
  return f;
}

LocateFloor locate_floor_from_extent(const std::vector<Vec3>& positions, double margin_m) {
  LocateFloor f;
  f.source = "the readings' extent";
  if (positions.empty()) throw Error("locate: no readings to take an extent from");
  Vec2 lo = positions.front().head<2>(), hi = lo;
  for (const Vec3& p : positions) lo = lo.cwiseMin(p.head<2>()), hi = hi.cwiseMax(p.head<2>());
  f.min_m = lo - Vec2::Constant(margin_m);
  f.max_m = hi + Vec2::Constant(margin_m);
  return f;
}

world::GridGeometry locate_grid(const LocateFloor& floor, double grid_m) {
  world::GridGeometry g;
  g.origin_m = floor.min_m;
  g.resolution_m = grid_m;
  const Vec2 extent = floor.max_m - floor.min_m;
  if (!(extent.x() > 0.0 && extent.y() > 0.0)) throw Error("locate: the floor has no area");
  const double nx = std::ceil(extent.x() / grid_m - 1e-9), ny = std::ceil(extent.y() / grid_m - 1e-9);
  if (nx * ny > 2.0e8) {
    std::ostringstream os;
    os << "a grid of " << nx << " x " << ny << " cells at " << grid_m << " m is too large: use a coarser grid";
    throw ConfigError("<locate options>", 0, "grid_m", os.str());
  }
  g.width = static_cast<int>(nx), g.height = static_cast<int>(ny);
  return g;
}

std::vector<DriveReadings> drive_readings(const io::SurveyCsv& csv) {
  std::vector<calibrate::RawReading> raw;
  raw.reserve(csv.rows.size());
  for (const auto& r : csv.rows) raw.push_back({r.position, r.node, r.rssi_dbm, r.time_s, r.line});
  const calibrate::Survey survey =
      calibrate::make_survey(raw, csv.has_time, csv.nodes, std::vector<Vec3>(csv.nodes.size(), Vec3::Zero()), csv.file);
  std::vector<DriveReadings> out;
  for (const auto& n : survey.nodes) {
    DriveReadings d;
    d.name = n.name;
    d.first_line = n.readings.empty() ? 0 : n.readings.front().line;
    for (const auto& r : n.readings) d.readings.push_back({r.position, r.rssi_dbm, r.path_m});
    out.push_back(std::move(d));
  }
  return out;
}

FreeFit free_log_distance_fit(const world::GridGeometry& grid, const std::vector<locate::PathReading>& readings,
                              const locate::LocateOptions& options) {
  FreeFit best;
  double best_rss = std::numeric_limits<double>::infinity();
  const double n = static_cast<double>(readings.size());
  double sy = 0.0, syy = 0.0;
  for (const auto& r : readings) sy += r.rssi_dbm, syy += r.rssi_dbm * r.rssi_dbm;
  const double d0 = options.reference_distance_m, dmin = options.min_distance_m;
  for (int iy = 0; iy < grid.height; ++iy)
    for (int ix = 0; ix < grid.width; ++ix) {
      const Vec2 c = grid.centre_of({ix, iy});
      double su = 0.0, suu = 0.0, suy = 0.0;
      for (const auto& r : readings) {
        const double d = std::max((r.position.head<2>() - c).norm(), dmin);
        const double u = -10.0 * std::log10(d / d0);
        su += u, suu += u * u, suy += u * r.rssi_dbm;
      }
      // OLS of y on (1, u): n_hat = cov(u, y) / var(u), P0 = mean(y) - n_hat mean(u).
      const double var = suu - su * su / n;
      if (!(var > 0.0)) continue;
      const double slope = (suy - su * sy / n) / var;
      const double p0 = (sy - slope * su) / n;
      const double rss = syy - sy * sy / n - slope * slope * var;
      if (rss < best_rss) best_rss = rss, best = {c, p0, slope, std::sqrt(std::max(0.0, rss) / n)};
    }
  return best;
}

NodeLocation locate_node(const std::string& name, const std::vector<locate::PathReading>& readings, double reference_z_m,
                         const LocateFloor& floor, const locate::LocateOptions& options,
                         const std::optional<Vec2>& truth, double curve_step_m) {
  options.validate();
  NodeLocation out;
  out.name = name;
  out.readings = readings.size();
  out.path_m = readings.empty() ? 0.0 : readings.back().path_m;
  const world::GridGeometry grid = locate_grid(floor, options.grid_m);
  locate::Belief belief(grid, floor.walls, reference_z_m, options);
  const std::vector<locate::Bin> bins = locate::bin_readings(readings, options.bin_m);
  out.bins = bins.size();
  double next_curve = curve_step_m;
  const auto curve_point = [&](double path_m) {
    const locate::Posterior p = belief.posterior();
    NodeLocation::CurvePoint cp;
    cp.path_m = path_m;
    const auto r90 = p.region(0.9);
    cp.r90_m = r90.radius_m;
    if (truth) cp.error_m = (p.mean_m().head<2>() - *truth).norm(), cp.inside_90 = p.inside(r90, *truth);
    out.curve.push_back(cp);
  };
  for (const locate::Bin& b : bins) {
    if (curve_step_m > 0.0 && b.path_m >= next_curve && belief.bins() > 0) {
      curve_point(b.path_m);
      while (next_curve <= b.path_m) next_curve += curve_step_m;
    }
    belief.add(b);
  }
  out.posterior = belief.posterior();
  const locate::Posterior& p = out.posterior;
  out.estimate_m = p.mean_m();
  out.map_m = p.map_m();
  out.height_mean_m = p.height_mean_m();
  out.height_sd_m = p.height_sd_m();
  out.r50 = p.region(0.5);
  out.r90 = p.region(0.9);
  out.p_within_radius = p.probability_within(out.estimate_m.head<2>(), options.radius_m);
  const auto k = static_cast<std::size_t>(std::max_element(p.probability.begin(), p.probability.end()) - p.probability.begin());
  const std::size_t cell = k % grid.size();
  out.radio = belief.radio_estimate({static_cast<int>(cell % static_cast<std::size_t>(grid.width)),
                                     static_cast<int>(cell / static_cast<std::size_t>(grid.width))},
                                    k / grid.size());
  out.baseline = free_log_distance_fit(grid, readings, options);
  if (curve_step_m > 0.0) curve_point(out.path_m);
  return out;
}

SimulatedDrive simulate_drive(const Scenario& scenario, std::uint64_t index, double path_m, const NodeDraw& draw) {
  Scenario s = scenario;
  if (s.objective.nodes.empty()) throw Error("locate: the scenario seeks no node");
  if (draw.random) {
    for (radio::Node& n : s.channel.nodes) {
      if (n.name != s.objective.nodes.front()) continue;
      Rng rng(episode_stream_seed(s.seed, index, Stream::kChannel));
      const Vec3 lo = s.world.bounds_min, hi = s.world.bounds_max;
      n.position = Vec3(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()), 0.0);
      n.height_m = draw.max_height_m * rng.uniform();
      n.antenna.exponent = draw.max_pattern_exponent * rng.uniform();
    }
  }
  const radio::Channel channel = episode_channel(s, s.seed, index);
  const auto node = channel.find_node(s.objective.nodes.front());
  if (!node) throw Error("locate: unknown node '" + s.objective.nodes.front() + "'");
  const world::FloorPlan floor = make_floor_plan(s);
  Rng walk(derive_seed(derive_seed(s.seed, index), "locate-drive"));
  Rng motor(episode_stream_seed(s.seed, index, Stream::kMotor));
  const double spacing = s.robot.speed_mps / s.measurement.packet_rate_hz;
  SimulatedDrive d;
  d.node_m = channel.node(*node).antenna_position();
  Vec3 p = s.robot.start, believed = p;
  double heading = 2.0 * std::numbers::pi * walk.uniform(), leg = 2.0 + 4.0 * walk.uniform(), travelled = 0.0;
  int stuck = 0;
  while (travelled < path_m && stuck < 1000) {
    const Vec3 step(spacing * std::cos(heading), spacing * std::sin(heading), 0.0);
    const world::Contact c = floor.sweep(p, step);
    const Vec3 moved = step * c.fraction;
    p += moved;
    const double len = moved.norm();
    travelled += len;
    leg -= len;
    if (len > 0.0) {
      const double sd = s.robot.motor_noise * std::sqrt(len);
      believed += moved + Vec3(sd * motor.normal(), sd * motor.normal(), 0.0);
    }
    if (c.blocked || leg <= 0.0) {
      heading = 2.0 * std::numbers::pi * walk.uniform(), leg = 2.0 + 4.0 * walk.uniform();
      stuck = len < 1e-9 ? stuck + 1 : 0;
      if (len < 1e-9) continue;
    }
    d.true_path.push_back(p);
    d.readings.push_back({believed, 0.0, travelled});
  }
  const auto rows = survey(channel, s.measurement, d.true_path, {static_cast<std::uint32_t>(*node)}, true,
                           episode_stream_seed(s.seed, index, Stream::kSensor));
  std::vector<locate::PathReading> heard;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].measured_dbm) heard.push_back({d.readings[i].position, *rows[i].measured_dbm, d.readings[i].path_m});
  d.readings = std::move(heard);
  return d;
}

}  // namespace rftaxis::experiment

namespace rftaxis::experiment {

std::vector<LocateCheckRow> locate_check(const Scenario& scenario, std::uint64_t first_episode, std::size_t episodes,
                                         double path_m, const NodeDraw& draw, const locate::LocateOptions& options) {
  const LocateFloor floor = locate_floor(scenario);
  std::vector<LocateCheckRow> rows;
  for (std::uint64_t k = first_episode; k < first_episode + episodes; ++k) {
    const SimulatedDrive d = simulate_drive(scenario, k, path_m, draw);
    LocateCheckRow r;
    r.episode = k;
    if (d.readings.empty()) {
      rows.push_back(r);
      continue;
    }
    const Vec2 truth = d.node_m.head<2>();
    const NodeLocation loc = locate_node(scenario.objective.nodes.front(), d.readings, 0.0, floor, options);
    r.error_m = (loc.estimate_m.head<2>() - truth).norm();
    r.baseline_error_m = (loc.baseline.position_m - truth).norm();
    r.r50_m = loc.r50.radius_m, r.r90_m = loc.r90.radius_m;
    r.inside_50 = loc.posterior.inside(loc.r50, truth);
    r.inside_90 = loc.posterior.inside(loc.r90, truth);
    r.p_within_radius = loc.p_within_radius;
    r.within_radius = r.error_m <= options.radius_m;
    r.readings = loc.readings, r.bins = loc.bins;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace rftaxis::experiment
