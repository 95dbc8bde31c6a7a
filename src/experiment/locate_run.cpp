#include "rftaxis/experiment/locate_run.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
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

NodeLocation locate_node(const std::string& name, const std::vector<locate::PathReading>& readings,
                         double reference_z_m, const LocateFloor& floor, const locate::LocateOptions& options,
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
  std::size_t added = 0;
  for (const locate::Bin& b : bins) {
    if (curve_step_m > 0.0 && b.path_m >= next_curve && added > 0) {
      curve_point(b.path_m);
      while (next_curve <= b.path_m) next_curve += curve_step_m;
    }
    belief.add(b);
    ++added;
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
  const auto k =
      static_cast<std::size_t>(std::max_element(p.probability.begin(), p.probability.end()) - p.probability.begin());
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
      const double height = draw.max_height_m * rng.uniform();
      // 2-D: a height above the robot's antenna plane; 3-D: the node's own z above the floor.
      if (s.world.dimensions == 3)
        n.position.z() = std::min(lo.z() + height, hi.z()), n.height_m = 0.0;
      else
        n.height_m = height;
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

namespace rftaxis::experiment {
namespace {

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json vec(const Vec2& v) { return {v.x(), v.y()}; }

}  // namespace

nlohmann::json locate_json(const NodeLocation& n, const locate::LocateOptions& options,
                           const std::optional<Vec3>& truth) {
  const locate::Posterior& p = n.posterior;
  nlohmann::json heights = nlohmann::json::array();
  for (std::size_t h = 0; h < p.heights_m.size(); ++h)
    heights.push_back({{"height_m", p.heights_m[h]}, {"p", p.height_probability[h]}});
  nlohmann::json j = {{"name", n.name},
                      {"readings", n.readings},
                      {"bins", n.bins},
                      {"path_m", n.path_m},
                      {"estimate_m", vec(n.estimate_m)},
                      {"map_m", vec(n.map_m)},
                      {"height_m",
                       {{"mean", n.height_mean_m},
                        {"sd", n.height_sd_m},
                        {"above_antenna_z_m", p.reference_z_m},
                        {"posterior", heights}}},
                      {"credible",
                       {{"r50_m", n.r50.radius_m},
                        {"r90_m", n.r90.radius_m},
                        {"area50_m2", n.r50.area_m2},
                        {"area90_m2", n.r90.area_m2}}},
                      {"p_within_radius", n.p_within_radius},
                      {"radius_m", options.radius_m},
                      {"evidence_weight", p.evidence_weight},
                      {"radio_at_map",
                       {{"p0_dbm", n.radio.theta[0]},
                        {"exponent", n.radio.theta[1]},
                        {"wall_loss_db", n.radio.theta[2]},
                        {"pattern_exponent", n.radio.theta[3]},
                        {"sd", {n.radio.theta_sd[0], n.radio.theta_sd[1], n.radio.theta_sd[2], n.radio.theta_sd[3]}},
                        {"sigma_db", n.radio.sigma_db}}},
                      {"baseline",
                       {{"method", "free log-distance fit (isotropic, no walls)"},
                        {"estimate_m", vec(n.baseline.position_m)},
                        {"p0_dbm", n.baseline.p0_dbm},
                        {"exponent", n.baseline.exponent},
                        {"rmse_db", n.baseline.rmse_db}}}};
  if (truth) {
    const Vec2 t = truth->head<2>();
    j["truth"] = {{"position_m", vec(*truth)},
                  {"error_m", (n.estimate_m.head<2>() - t).norm()},
                  {"map_error_m", (n.map_m.head<2>() - t).norm()},
                  {"inside_50", p.inside(n.r50, t)},
                  {"inside_90", p.inside(n.r90, t)},
                  {"baseline_error_m", (n.baseline.position_m - t).norm()}};
  }
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& c : n.curve) {
    nlohmann::json cj = {{"path_m", c.path_m}, {"r90_m", c.r90_m}};
    if (c.error_m >= 0.0) cj["error_m"] = c.error_m, cj["inside_90"] = c.inside_90;
    curve.push_back(cj);
  }
  j["curve"] = curve;
  return j;
}

LocateReport run_locate(const LocateRequest& q) {
  q.options.validate();
  LocateReport out;
  const io::SurveyCsv csv = io::read_survey_csv(q.survey);
  const std::string file = q.survey.string();
  std::vector<DriveReadings> drives = drive_readings(csv);
  if (q.nodes.empty()) {
    out.drives = drives;
  } else {
    for (const auto& name : q.nodes) {
      const auto it = std::find_if(drives.begin(), drives.end(), [&](const auto& d) { return d.name == name; });
      if (it == drives.end()) throw ConfigError(file, 0, "--node", "node '" + name + "' has no readings in the survey");
      out.drives.push_back(*it);
    }
  }
  for (const auto& d : out.drives)
    if (d.readings.size() < kMinLocateReadings)
      throw ConfigError(file, d.first_line, "node",
                        "node '" + d.name + "' has " + std::to_string(d.readings.size()) +
                            " readings, fewer than the " + std::to_string(kMinLocateReadings) + " a belief needs");
  if (q.bounds) {
    const auto& b = *q.bounds;
    if (!(b[2] > b[0]) || !(b[3] > b[1]))
      throw ConfigError("<command line>", 0, "--bounds", "needs X1 > X0 and Y1 > Y0");
    if (q.scenario) out.floor = locate_floor(*q.scenario);
    out.floor.min_m = Vec2(b[0], b[1]), out.floor.max_m = Vec2(b[2], b[3]);
    out.floor.source = q.scenario ? q.scenario->source + " (bounds from --bounds)" : "--bounds";
    if (q.scenario && q.scenario->world.map_grid) {
      // The map must still cover the bounds asked for.
      Scenario s = *q.scenario;
      s.world.bounds_min.head<2>() = out.floor.min_m, s.world.bounds_max.head<2>() = out.floor.max_m;
      (void)locate_floor(s);
    }
  } else if (q.scenario) {
    out.floor = locate_floor(*q.scenario);
  } else {
    std::vector<Vec3> all;
    for (const auto& d : out.drives)
      for (const auto& r : d.readings) all.push_back(r.position);
    out.floor = locate_floor_from_extent(all, q.margin_m);
  }
  // Memory, before any allocation.
  const world::GridGeometry grid = locate_grid(out.floor, q.options.grid_m);
  const double need = locate::belief_memory_bytes(grid, q.options.heights_m.size());
  if (need > q.options.max_memory_bytes) {
    std::ostringstream os;
    os << "a belief over " << grid.width << " x " << grid.height << " cells x " << q.options.heights_m.size()
       << " heights needs " << std::setprecision(3) << need / 1e6 << " MB, more than the limit of "
       << q.options.max_memory_bytes / 1e6 << " MB: use a coarser grid or fewer heights";
    throw ConfigError("<locate options>", 0, "grid_m", os.str());
  }
  if (q.truth)
    for (const auto& p : io::read_node_positions_csv(*q.truth)) out.truth[p.name] = p.position;
  nlohmann::json nodes = nlohmann::json::array();
  for (const auto& d : out.drives) {
    // The receiver's antenna height: the readings' median z (a ground robot's tag; heights are above it).
    std::vector<double> zs;
    for (const auto& r : d.readings) zs.push_back(r.position.z());
    std::nth_element(zs.begin(), zs.begin() + static_cast<std::ptrdiff_t>(zs.size() / 2), zs.end());
    const double z_ref = zs[zs.size() / 2];
    const auto t = out.truth.find(d.name);
    const std::optional<Vec3> truth = t == out.truth.end() ? std::nullopt : std::optional<Vec3>(t->second);
    const std::optional<Vec2> t2 = truth ? std::optional<Vec2>(truth->head<2>()) : std::nullopt;
    out.nodes.push_back(locate_node(d.name, d.readings, z_ref, out.floor, q.options, t2, q.curve_step_m));
    nodes.push_back(locate_json(out.nodes.back(), q.options, truth));
  }
  out.json = {{"survey", file},
              {"floor", out.floor.source},
              {"bounds_m", {out.floor.min_m.x(), out.floor.min_m.y(), out.floor.max_m.x(), out.floor.max_m.y()}},
              {"walls", out.floor.walls.size()},
              {"grid_m", q.options.grid_m},
              {"heights_m", q.options.heights_m},
              {"bin_m", q.options.bin_m},
              {"correlation_m", q.options.correlation_m},
              {"nodes", nodes}};
  return out;
}

}  // namespace rftaxis::experiment
