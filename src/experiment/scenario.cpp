#include "rftaxis/experiment/scenario.hpp"

#include "rftaxis/experiment/field_survey.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>

#include "rftaxis/io/map_file.hpp"
#include "rftaxis/world/grid_edges.hpp"
#include "survey_field_reader.hpp"
#include "yaml_reader.hpp"

namespace rftaxis::experiment {

using detail::MapReader;

bool WorldSpec::contains(const Vec3& p) const {
  for (int i = 0; i < dimensions; ++i)
    if (p[i] < bounds_min[i] || p[i] > bounds_max[i]) return false;
  return true;
}

Vec3 WorldSpec::clamp(const Vec3& p) const {
  Vec3 out = p;
  for (int i = 0; i < dimensions; ++i) out[i] = std::clamp(p[i], bounds_min[i], bounds_max[i]);
  if (dimensions == 2) out.z() = 0.0;
  return out;
}

std::string to_string(TaxisSpec::Algorithm a) {
  switch (a) {
    case TaxisSpec::Algorithm::kFdsa: return "fdsa";
    case TaxisSpec::Algorithm::kSpsa: return "spsa";
    case TaxisSpec::Algorithm::kRdsa: return "rdsa";
    case TaxisSpec::Algorithm::kChemotaxis: return "chemotaxis";
    case TaxisSpec::Algorithm::kContinuous: return "continuous";
    case TaxisSpec::Algorithm::kSearch: return "search";
  }
  return "?";
}

std::string to_string(TaxisSpec::Estimator e) {
  return e == TaxisSpec::Estimator::kLinearFit ? "linear_fit" : "central_difference";
}

world::FloorPlan make_floor_plan(const Scenario& s) {
  std::vector<world::Barrier> all = s.world.barriers;
  all.insert(all.end(), s.world.map_outline.begin(), s.world.map_outline.end());
  return world::FloorPlan(std::move(all), s.world.bounds_min, s.world.bounds_max, s.world.dimensions,
                          s.robot.radius_m);
}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", 0, text, "expected key.path=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {

// "[x0, x1] x [y0, y1] m", the area a map's cells cover.
std::string map_extent(const world::GridGeometry& g) {
  std::ostringstream os;
  os << "covering [" << g.origin_m.x() << ", " << g.max_m().x() << "] x [" << g.origin_m.y() << ", " << g.max_m().y()
     << "] m";
  return os.str();
}

// world.map: a ROS map_server map (io::read_map_file). Its blocked cells' outline blocks the robot;
// its occupied cells' outline becomes radio walls of half world.map_loss_db each, so a ray through
// a run of occupied cells loses map_loss_db once (world/grid_edges.hpp). The file is found relative
// to the scenario's folder.
void read_map(const MapReader& w, Scenario& s) {
  const std::string name = w.text("map");
  std::filesystem::path file(name);
  if (file.is_relative() && s.source.front() != '<') file = std::filesystem::path(s.source).parent_path() / file;
  world::OccupancyGrid grid;
  try {
    grid = io::read_map_file(file);
  } catch (const ConfigError& e) {
    // The map file itself cannot be opened: that is the scenario's line naming it.
    if (e.key() == "<file>" && e.file() == file.string()) w.fail("map", "cannot open map file '" + file.string() + "'");
    // The map's own file and key, and which scenario key named it.
    throw ConfigError(e.file(), e.line(), e.key(), e.reason() + " (the map of " + w.key_path("map") + " in " + s.source + ")");
  }
  s.world.map_file = name;
  s.inputs.push_back(file);
  s.inputs.push_back(io::read_map_yaml(file).image_file);
  s.world.map_resolution_m = grid.geometry.resolution_m;
  s.world.map_loss_db = w.number("map_loss_db", 6.0);
  w.check("map_loss_db", s.world.map_loss_db >= 0.0 && s.world.map_loss_db <= 100.0, "must be in [0, 100] dB");
  const double z_min = s.world.dimensions == 3 ? s.world.bounds_min.z() : -std::numeric_limits<double>::infinity();
  const double z_max = s.world.dimensions == 3 ? s.world.bounds_max.z() : std::numeric_limits<double>::infinity();
  // Issue 26: the map's outline (the edges of its free space) must lie within world.bounds. Free
  // cells beyond the bounds are floor the robot can never reach, the sign of a map origin or bounds
  // that do not match; blocked cells there are harmless (a map padded with unknown cells, as
  // map_server maps are, still loads: a ray between two points in the box never leaves it). The
  // slack is the rounding of origin + k x resolution (a few ulp of the largest coordinate), far
  // below any cell.
  const world::GridGeometry& g = grid.geometry;
  const double slack = 8.0 * std::numeric_limits<double>::epsilon() *
                       (g.origin_m.cwiseAbs().maxCoeff() + g.resolution_m * std::max(g.width, g.height) +
                        std::max(s.world.bounds_min.head<2>().cwiseAbs().maxCoeff(),
                                 s.world.bounds_max.head<2>().cwiseAbs().maxCoeff()));
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& e : world::obstacle_edges(grid)) {
    s.world.map_outline.push_back({e.from, e.to, z_min, z_max});
    lo = lo.cwiseMin(e.from).cwiseMin(e.to), hi = hi.cwiseMax(e.from).cwiseMax(e.to);
  }
  if (lo.x() < s.world.bounds_min.x() - slack || lo.y() < s.world.bounds_min.y() - slack ||
      hi.x() > s.world.bounds_max.x() + slack || hi.y() > s.world.bounds_max.y() + slack) {
    std::ostringstream os;
    os << "the outline of the map's free cells (" << file.string() << ") spans [" << lo.x() << ", " << hi.x()
       << "] x [" << lo.y() << ", " << hi.y() << "] m, outside world.bounds [" << s.world.bounds_min.x() << ", "
       << s.world.bounds_max.x() << "] x [" << s.world.bounds_min.y() << ", " << s.world.bounds_max.y()
       << "] m: widen the bounds or check the map's origin and resolution";
    w.fail("map", os.str());
  }
  for (const auto& e : world::wall_edges(grid)) {
    radio::Wall wall;
    wall.from = e.from, wall.to = e.to, wall.loss_db = 0.5 * s.world.map_loss_db;
    wall.z_min_m = z_min, wall.z_max_m = z_max;
    s.channel.walls.push_back(wall);
  }
  s.world.map_grid = std::make_shared<const world::OccupancyGrid>(std::move(grid));
}

void read_world(const MapReader& top, Scenario& s) {
  const MapReader w = top.map("world");
  const int dims = w.integer("dimensions", 2);
  w.check("dimensions", dims == 2 || dims == 3, "must be 2 or 3");
  s.world.dimensions = dims;
  s.channel.dimensions = dims;
  const MapReader b = w.map("bounds");
  s.world.bounds_min = b.vector("min", dims);
  s.world.bounds_max = b.vector("max", dims);
  for (int i = 0; i < dims; ++i)
    if (!(s.world.bounds_max[i] > s.world.bounds_min[i]))
      b.fail("max", "must exceed min on every axis (axis " + std::to_string(i) + ")");
  b.finish();
  for (const MapReader& wr : w.map_list("walls")) {
    radio::Wall wall;
    wall.from = wr.vector("from", 2).head<2>();
    wall.to = wr.vector("to", 2).head<2>();
    wall.loss_db = wr.number("loss_db");
    wr.check("loss_db", wall.loss_db >= 0.0, "must be >= 0 dB");
    if ((wall.to - wall.from).norm() == 0.0) wr.fail("to", "wall has zero length");
    if (dims == 3) {
      wall.z_min_m = wr.number("z_min_m", s.world.bounds_min.z());
      wall.z_max_m = wr.number("z_max_m", s.world.bounds_max.z());
      wr.check("z_max_m", wall.z_max_m > wall.z_min_m, "must exceed z_min_m");
    }
    // A wall blocks the robot unless it is a radio-only partition (a glass pane the robot may
    // not cross is still a wall; a notional one for the radio is not).
    const bool blocks = wr.boolean("blocks_robot", true);
    if (blocks) s.world.barriers.push_back({wall.from, wall.to, wall.z_min_m, wall.z_max_m});
    s.world.wall_blocks.push_back(blocks);
    wr.finish();
    s.channel.walls.push_back(wall);
  }
  if (w.has("map")) read_map(w, s);
  w.finish();
}

void read_radio(const MapReader& top, Scenario& s) {
  const MapReader r = top.map("radio");
  s.channel.frequency_hz = r.number("frequency_hz", 2.4e9);
  r.check("frequency_hz", s.channel.frequency_hz > 0.0, "must be > 0 Hz");
  {
    const MapReader pl = r.map("path_loss");
    const int model = pl.choice("model", {"log_distance", "friis"}, 0);
    if (model == 0) {
      radio::LogDistancePathLoss m;
      m.exponent = pl.number("exponent", 3.0);
      pl.check("exponent", m.exponent > 0.0, "must be > 0");
      m.reference_distance_m = pl.number("reference_distance_m", 1.0);
      pl.check("reference_distance_m", m.reference_distance_m > 0.0, "must be > 0 m");
      // Default L0: Friis at d0 and the carrier frequency.
      const radio::FriisPathLoss friis{s.channel.frequency_hz, 1.0, 0.0};
      m.reference_loss_db = pl.number("reference_loss_db", friis.loss_db(m.reference_distance_m));
      m.near_field = pl.choice("near_field", {"flat", "continued"}, 0) == 1
                         ? radio::LogDistancePathLoss::NearField::kContinued
                         : radio::LogDistancePathLoss::NearField::kFlat;
      m.min_distance_m = pl.number("min_distance_m", std::min(m.min_distance_m, m.reference_distance_m));
      pl.check("min_distance_m", m.min_distance_m > 0.0 && m.min_distance_m <= m.reference_distance_m,
               "must be in (0, reference_distance_m] m");
      s.channel.path_loss = m;
    } else {
      radio::FriisPathLoss m;
      m.frequency_hz = s.channel.frequency_hz;
      m.system_loss = pl.number("system_loss", 1.0);
      pl.check("system_loss", m.system_loss >= 1.0, "must be >= 1 (linear)");
      m.min_loss_db = pl.number("min_loss_db", 0.0);
      s.channel.path_loss = m;
    }
    pl.finish();
  }
  if (r.has("shadowing")) {
    const MapReader sh = r.map("shadowing");
    radio::ShadowingSpec spec;
    spec.sigma_db = sh.number("sigma_db");
    sh.check("sigma_db", spec.sigma_db >= 0.0, "must be >= 0 dB");
    spec.correlation_m = sh.number("correlation_m");
    sh.check("correlation_m", spec.correlation_m > 0.0, "must be > 0 m");
    spec.components = sh.integer("components", spec.components);
    spec.min_scale_m = sh.number("min_scale_m", spec.min_scale_m);
    sh.check("min_scale_m", spec.min_scale_m < 0.0 || spec.min_scale_m <= 10.0 * spec.correlation_m,
             "must be <= 10 x correlation_m (0 = exact Gudmundson, absent = correlation_m / 4)");
    sh.check("components", spec.components >= 1 && spec.components <= 100000, "must be in [1, 100000]");
    sh.finish();
    s.channel.shadowing = spec;
  } else {
    r.map("shadowing");  // mark as known
  }
  {
    const MapReader f = r.map("fading");
    radio::FadingSpec& spec = s.channel.fading;
    spec.model = f.choice("model", {"none", "multipath"}, 0) == 1 ? radio::FadingSpec::Model::kMultipath
                                                                 : radio::FadingSpec::Model::kNone;
    spec.paths = f.integer("paths", spec.paths);
    f.check("paths", spec.paths >= 1 && spec.paths <= 10000, "must be in [1, 10000]");
    spec.rician_k = f.number("rician_k", 0.0);
    f.check("rician_k", spec.rician_k >= 0.0, "must be >= 0 (linear K factor)");
    spec.floor_db = f.number("floor_db", spec.floor_db);
    f.check("floor_db", spec.floor_db < 0.0, "must be < 0 dB");
    f.finish();
  }
  radio::MeasurementSpec& m = s.measurement;
  m.noise_sigma_db = r.number("noise_sigma_db", m.noise_sigma_db);
  r.check("noise_sigma_db", m.noise_sigma_db >= 0.0, "must be >= 0 dB");
  m.quantization_db = r.number("quantization_db", m.quantization_db);
  r.check("quantization_db", m.quantization_db >= 0.0, "must be >= 0 dB (0 = no rounding)");
  m.sensitivity_dbm = r.number("sensitivity_dbm", m.sensitivity_dbm);
  m.packet_rate_hz = r.number("packet_rate_hz", m.packet_rate_hz);
  r.check("packet_rate_hz", m.packet_rate_hz > 0.0 && m.packet_rate_hz <= 10000.0, "must be in (0, 10000] Hz");
  m.packet_loss = r.number("packet_loss", m.packet_loss);
  r.check("packet_loss", m.packet_loss >= 0.0 && m.packet_loss < 1.0, "must be in [0, 1)");
  if (r.has("survey")) s.survey = detail::read_survey_spec(r.map("survey"));
  r.finish();
}

void read_nodes(const MapReader& top, Scenario& s) {
  const auto nodes = top.map_list("nodes");
  if (nodes.empty()) top.fail("nodes", "at least one node is required");
  for (const MapReader& nr : nodes) {
    radio::Node n;
    n.name = nr.text("name");
    nr.check("name", !n.name.empty(), "must not be empty");
    for (const auto& other : s.channel.nodes)
      if (other.name == n.name) nr.fail("name", "duplicate node name '" + n.name + "'");
    n.position = nr.vector("position", s.world.dimensions);
    if (!s.world.contains(n.position)) nr.fail("position", "node is outside world.bounds");
    if (s.world.map_grid) {
      // Issue 26: a node beyond the map is refused too: the map says nothing of its cell, and the
      // robot counts beyond the map as blocked. Unknown cells will do to extend it.
      const auto& grid = *s.world.map_grid;
      const auto cell = grid.geometry.cell_of(n.position.head<2>());
      if (!grid.geometry.contains(cell))
        nr.fail("position", "node is outside world.map (" + s.world.map_file + ", " + map_extent(grid.geometry) +
                                "): the map must cover every node (unknown cells will do)");
      if (grid.at(cell) == world::Occupancy::kOccupied)
        nr.fail("position", "node is inside an occupied cell of world.map (" + s.world.map_file + ")");
    }
    n.tx_power_dbm = nr.number("tx_power_dbm", 20.0);
    nr.check("tx_power_dbm", n.tx_power_dbm >= -50.0 && n.tx_power_dbm <= 60.0, "must be in [-50, 60] dBm");
    if (nr.has("height_m")) {
      nr.check("height_m", s.world.dimensions == 2, "only in a 2-D world: a 3-D world gives the height as position's z");
      n.height_m = nr.number("height_m");
      nr.check("height_m", std::abs(n.height_m) <= 100.0, "must be in [-100, 100] m");
    }
    if (nr.has("antenna")) {
      const MapReader a = nr.map("antenna");
      n.antenna.exponent = a.number("elevation_exponent");
      a.check("elevation_exponent", n.antenna.exponent >= 0.0 && n.antenna.exponent <= 50.0,
              "must be in [0, 50] (cos^q of the elevation; 0: isotropic)");
      a.finish();
    }
    nr.finish();
    s.channel.nodes.push_back(n);
    s.node_position_at.push_back(nr.location("position"));
  }
}

void read_robot(const MapReader& top, Scenario& s) {
  const MapReader r = top.map("robot");
  RobotSpec& robot = s.robot;
  robot.platform = r.choice("platform", {"ground", "flying"}, 0) == 1 ? RobotSpec::Platform::kFlying
                                                                     : RobotSpec::Platform::kGround;
  const bool default_start = !r.has("start");
  robot.start = default_start ? s.world.clamp(robot.start) : r.vector("start", s.world.dimensions);
  if (!s.world.contains(robot.start)) r.fail("start", "start is outside world.bounds");
  robot.radius_m = r.number("radius_m", robot.radius_m);
  r.check("radius_m", robot.radius_m >= 0.0 && robot.radius_m <= 5.0, "must be in [0, 5] m");
  robot.speed_mps = r.number("speed_mps", robot.speed_mps);
  r.check("speed_mps", robot.speed_mps > 0.0 && robot.speed_mps <= 50.0, "must be in (0, 50] m/s");
  robot.motor_noise = r.number("motor_noise", robot.motor_noise);
  r.check("motor_noise", robot.motor_noise >= 0.0 && robot.motor_noise < 1.0, "must be in [0, 1) m/sqrt(m)");
  robot.heading_noise_rad = r.number("heading_noise_rad", robot.heading_noise_rad);
  r.check("heading_noise_rad", robot.heading_noise_rad >= 0.0 && robot.heading_noise_rad < 0.5,
          "must be in [0, 0.5) rad/sqrt(m)");
  robot.hover_jitter_m = r.number("hover_jitter_m", robot.platform == RobotSpec::Platform::kFlying ? 0.1 : 0.0);
  r.check("hover_jitter_m", robot.hover_jitter_m >= 0.0 && robot.hover_jitter_m < 10.0, "must be in [0, 10) m");
  if (robot.platform == RobotSpec::Platform::kGround && robot.hover_jitter_m > 0.0)
    r.fail("hover_jitter_m", "only a flying robot hovers (platform: flying)");
  for (int i = 0; i < s.world.dimensions; ++i)
    r.check("radius_m", s.world.bounds_max[i] - s.world.bounds_min[i] > 2.0 * robot.radius_m,
            "the robot does not fit between world.bounds");
  const world::FloorPlan floor = make_floor_plan(s);
  if (default_start && !floor.free(robot.start)) {
    // Issue 26: the default (2, 2[, 0]) clamped onto the bound of a narrow world (1 m wide) made
    // every command fail, `rftaxis field` too, which drives no robot. Then it is clamped into the
    // bounds shrunk by the radius + 5 cm (by half the width where the world is narrower: its
    // middle); a default start that was free stays where it was.
    for (int i = 0; i < s.world.dimensions; ++i) {
      const double lo = s.world.bounds_min[i], hi = s.world.bounds_max[i];
      const double margin = std::min(robot.radius_m + 0.05, 0.5 * (hi - lo));
      robot.start[i] = std::clamp(robot.start[i], lo + margin, hi - margin);
    }
  }
  if (s.world.map_grid) {
    // Issue 26: the start against the map's cells, not only its outline: a start deep inside a
    // blocked region (an unknown area, a thick occupied block, beyond the map) touches no edge of
    // the outline, so the footprint check alone passed it. A free cell under the centre and a
    // footprint that crosses no edge put the whole robot on free cells.
    const world::OccupancyGrid& grid = *s.world.map_grid;
    const world::CellIndex cell = grid.geometry.cell_of(robot.start.head<2>());
    if (grid.blocks(cell)) {
      const std::string what = !grid.geometry.contains(cell)       ? "lies outside world.map (" + map_extent(grid.geometry) + ")"
                               : grid.at(cell) == world::Occupancy::kOccupied ? "lies in an occupied cell of world.map"
                                                                              : "lies in an unknown cell of world.map";
      r.fail("start", std::string(default_start ? "the default start (" : "the start (") + round_trip(robot.start.x()) +
                          ", " + round_trip(robot.start.y()) + (default_start ? "; robot.start not given) " : ") ") +
                          what + " (" + s.world.map_file + "): the robot must start on a free cell");
    }
  }
  if (!floor.free(robot.start))
    r.fail("start", "the robot (radius_m " + round_trip(robot.radius_m) + ") at its " +
                        (default_start ? "default start (" + round_trip(robot.start.x()) + ", " +
                                             round_trip(robot.start.y()) + "; robot.start not given)"
                                       : std::string("start")) +
                        " overlaps an obstacle (a blocking wall, a blocked map cell or the bounds)");
  r.finish();
}

void read_taxis(const MapReader& top, Scenario& s) {
  const MapReader t = top.map("taxis");
  TaxisSpec& taxis = s.taxis;
  taxis.algorithm = static_cast<TaxisSpec::Algorithm>(
      t.choice("algorithm", {"fdsa", "spsa", "rdsa", "chemotaxis", "continuous", "search"}, 0));
  taxis.estimator = static_cast<TaxisSpec::Estimator>(t.choice("estimator", {"central_difference", "linear_fit"}, 0));
  const bool gradient_sa = taxis.algorithm == TaxisSpec::Algorithm::kFdsa ||
                           taxis.algorithm == TaxisSpec::Algorithm::kSpsa ||
                           taxis.algorithm == TaxisSpec::Algorithm::kRdsa;
  auto note_ignored = [&](const std::string& key) {
    if (t.has(key)) taxis.ignored.push_back("taxis." + key);
  };
  if (taxis.algorithm != TaxisSpec::Algorithm::kFdsa) note_ignored("estimator");
  if (!gradient_sa) note_ignored("gains");
  if (t.has("gains") && t.raw("gains").IsScalar()) {
    const std::string g = t.text("gains", "");
    if (g != "calibrate") t.fail("gains", "expected a mapping {a, A, alpha, h, gamma} or 'calibrate'");
    taxis.gains.calibrate = true;
  } else {
    const MapReader g = t.map("gains");
    GainsSpec& gs = taxis.gains;
    gs.calibrate = g.boolean("calibrate", false);
    gs.a = g.number("a", gs.a);
    g.check("a", gs.a > 0.0, "must be > 0");
    gs.A = g.number("A", gs.A);
    g.check("A", gs.A >= 0.0, "must be >= 0");
    gs.alpha = g.number("alpha", gs.alpha);
    g.check("alpha", gs.alpha > 0.0 && gs.alpha <= 1.0, "must be in (0, 1]");
    gs.h = g.number("h", gs.h);
    g.check("h", gs.h > 0.0, "must be > 0 m");
    gs.gamma = g.number("gamma", gs.gamma);
    g.check("gamma", gs.gamma >= 0.0 && gs.gamma < gs.alpha, "must be in [0, alpha)");
    gs.first_step_m = g.number("first_step_m", gs.first_step_m);
    g.check("first_step_m", gs.first_step_m > 0.0, "must be > 0 m");
    g.finish();
  }
  taxis.max_step_m = t.number("max_step_m", taxis.max_step_m);
  t.check("max_step_m", taxis.max_step_m > 0.0, "must be > 0 m");
  taxis.iterations = t.integer("iterations", taxis.iterations);
  t.check("iterations", taxis.iterations >= 1 && taxis.iterations <= 1000000, "must be in [1, 1e6]");
  taxis.packets_per_probe = t.integer("packets_per_probe", taxis.packets_per_probe);
  t.check("packets_per_probe", taxis.packets_per_probe >= 1, "must be >= 1");
  taxis.min_packets = t.integer("min_packets", taxis.min_packets);
  t.check("min_packets", taxis.min_packets >= 1 && taxis.min_packets <= taxis.packets_per_probe,
          "must be in [1, packets_per_probe]");
  taxis.average_iterates = t.boolean("average_iterates", taxis.average_iterates);
  taxis.time_budget_s = t.number("time_budget_s", 0.0);
  t.check("time_budget_s", taxis.time_budget_s >= 0.0, "must be >= 0 s (0 = none)");
  taxis.distance_budget_m = t.number("distance_budget_m", 0.0);
  t.check("distance_budget_m", taxis.distance_budget_m >= 0.0, "must be >= 0 m (0 = none)");
  taxis.stop_window = t.integer("stop_window", taxis.stop_window);
  t.check("stop_window", taxis.stop_window >= 0 && taxis.stop_window <= taxis.iterations,
          "must be in [0, iterations] (0 = no stopping rule)");
  taxis.stop_drift_ratio = t.number("stop_drift_ratio", taxis.stop_drift_ratio);
  t.check("stop_drift_ratio", taxis.stop_drift_ratio > 0.0 && taxis.stop_drift_ratio < 1.0, "must be in (0, 1)");
  if (!gradient_sa) {
    note_ignored("stop_window");
    note_ignored("stop_drift_ratio");
  }
  if (taxis.algorithm != TaxisSpec::Algorithm::kChemotaxis) note_ignored("chemotaxis");
  {
    const MapReader c = t.map("chemotaxis");
    ChemotaxisSpec& cs = taxis.chemotaxis;
    cs.run_length_m = c.number("run_length_m", cs.run_length_m);
    c.check("run_length_m", cs.run_length_m > 0.0, "must be > 0 m");
    cs.hysteresis_db = c.number("hysteresis_db", cs.hysteresis_db);
    c.check("hysteresis_db", cs.hysteresis_db >= 0.0, "must be >= 0 dB");
    cs.packets = c.integer("packets", cs.packets);
    c.check("packets", cs.packets >= 1, "must be >= 1");
    c.finish();
  }
  if (taxis.algorithm != TaxisSpec::Algorithm::kContinuous) note_ignored("continuous");
  {
    const MapReader c = t.map("continuous");
    ContinuousSpec& cs = taxis.continuous;
    cs.window_m = c.number("window_m", cs.window_m);
    c.check("window_m", cs.window_m > 0.0, "must be > 0 m");
    cs.weave_amplitude_m = c.number("weave_amplitude_m", cs.weave_amplitude_m);
    c.check("weave_amplitude_m", cs.weave_amplitude_m >= 0.0, "must be >= 0 m");
    cs.weave_period_m = c.number("weave_period_m", cs.weave_period_m);
    c.check("weave_period_m", cs.weave_period_m > 0.0, "must be > 0 m");
    cs.max_turn_rate_radps = c.number("max_turn_rate_radps", cs.max_turn_rate_radps);
    c.check("max_turn_rate_radps", cs.max_turn_rate_radps > 0.0, "must be > 0 rad/s");
    cs.arrival_radius_m = c.number("arrival_radius_m", cs.arrival_radius_m);
    c.check("arrival_radius_m", cs.arrival_radius_m > 0.0, "must be > 0 m");
    cs.min_prominence_db = c.number("min_prominence_db", cs.min_prominence_db);
    c.check("min_prominence_db", cs.min_prominence_db >= 0.0, "must be >= 0 dB (0 = no peak check)");
    cs.escape_m = c.number("escape_m", cs.escape_m);
    cs.fit_peak = c.boolean("fit_peak", cs.fit_peak);
    cs.tracked_fit = c.boolean("tracked_fit", cs.tracked_fit);
    cs.fit_tolerance_se = c.number("fit_tolerance_se", cs.fit_tolerance_se);
    c.check("fit_tolerance_se", cs.fit_tolerance_se >= 0.0 && cs.fit_tolerance_se <= 1.0,
            "must be in [0, 1] standard errors (0 = always three passes)");
    if (c.has("peak_core_radii_m")) cs.peak_core_radii_m = c.number_list("peak_core_radii_m");
    c.check("peak_core_radii_m", !cs.peak_core_radii_m.empty() && cs.peak_core_radii_m.size() <= 16,
            "must list 1 to 16 radii");
    for (const double r : cs.peak_core_radii_m) c.check("peak_core_radii_m", r > 0.0 && r <= 10.0, "radii must be in (0, 10] m");
    c.check("escape_m", cs.escape_m > 0.0, "must be > 0 m");
    cs.prominence_radius_m = c.number("prominence_radius_m", cs.prominence_radius_m);
    c.check("prominence_radius_m", cs.prominence_radius_m > 0.0 && cs.prominence_radius_m <= 50.0, "must be in (0, 50] m");
    cs.follow_limit_m = c.number("follow_limit_m", cs.follow_limit_m);
    c.check("follow_limit_m", cs.follow_limit_m > 0.0, "must be > 0 m");
    c.finish();
  }
  if (taxis.algorithm != TaxisSpec::Algorithm::kSearch) note_ignored("search");
  {
    const MapReader c = t.map("search");
    SearchSpec& ss = taxis.search;
    ss.level = c.number("level", ss.level);
    c.check("level", ss.level > 0.0 && ss.level < 1.0, "must be in (0, 1)");
    ss.radius_m = c.number("radius_m", ss.radius_m);
    c.check("radius_m", ss.radius_m >= 0.0 && ss.radius_m <= 100.0, "must be in [0, 100] m (0: success_radius_m)");
    ss.replan_m = c.number("replan_m", ss.replan_m);
    c.check("replan_m", ss.replan_m >= 0.1 && ss.replan_m <= 100.0, "must be in [0.1, 100] m");
    ss.lookahead_m = c.number("lookahead_m", ss.lookahead_m);
    c.check("lookahead_m", ss.lookahead_m >= ss.replan_m && ss.lookahead_m <= 1000.0,
            "must be in [replan_m, 1000] m");
    ss.hypotheses = c.integer("hypotheses", ss.hypotheses);
    c.check("hypotheses", ss.hypotheses >= 2 && ss.hypotheses <= 4096, "must be in [2, 4096]");
    ss.ring_m = c.number("ring_m", ss.ring_m);
    c.check("ring_m", ss.ring_m > 0.0 && ss.ring_m <= 1000.0, "must be in (0, 1000] m");
    ss.nats_per_metre = c.number("nats_per_metre", ss.nats_per_metre);
    c.check("nats_per_metre", ss.nats_per_metre >= 0.0 && ss.nats_per_metre <= 1000.0, "must be in [0, 1000] nats/m");
    ss.max_path_m = c.number("max_path_m", ss.max_path_m);
    c.check("max_path_m", ss.max_path_m > 0.0, "must be > 0 m");
    ss.grid_m = c.number("grid_m", ss.grid_m);
    c.check("grid_m", ss.grid_m >= 0.05 && ss.grid_m <= 5.0, "must be in [0.05, 5] m");
    ss.bin_m = c.number("bin_m", ss.bin_m);
    c.check("bin_m", ss.bin_m >= 0.05 && ss.bin_m <= 10.0, "must be in [0.05, 10] m");
    ss.correlation_m = c.number("correlation_m", ss.correlation_m);
    c.check("correlation_m", ss.correlation_m >= 0.0 && ss.correlation_m <= 100.0, "must be in [0, 100] m (0: every bin counts fully)");
    if (c.has("heights_m")) ss.heights_m = c.number_list("heights_m");
    c.check("heights_m", !ss.heights_m.empty() && ss.heights_m.size() <= 64, "must list 1 to 64 heights");
    for (std::size_t i = 0; i < ss.heights_m.size(); ++i) {
      c.check("heights_m", ss.heights_m[i] >= -20.0 && ss.heights_m[i] <= 50.0, "heights must be in [-20, 50] m");
      c.check("heights_m", i == 0 || ss.heights_m[i] > ss.heights_m[i - 1], "heights must increase");
    }
    c.finish();
  }
  t.finish();
}

void read_objective(const MapReader& top, Scenario& s) {
  const MapReader o = top.map("objective");
  const bool seek = o.has("seek"), bridge = o.has("bridge");
  if (seek == bridge) {
    if (o.keys().empty()) {  // default: seek the first node
      s.objective = {ObjectiveSpec::Kind::kSeek, {s.channel.nodes.front().name}};
      o.finish();
      return;
    }
    o.fail(seek ? "bridge" : "seek", "give exactly one of seek: NODE or bridge: [A, B]");
  }
  auto known = [&](const std::string& key, const std::string& name) {
    for (const auto& n : s.channel.nodes)
      if (n.name == name) return;
    o.fail(key, "unknown node '" + name + "'");
  };
  if (seek) {
    s.objective = {ObjectiveSpec::Kind::kSeek, {o.text("seek")}};
    known("seek", s.objective.nodes[0]);
  } else {
    s.objective = {ObjectiveSpec::Kind::kBridge, o.text_list("bridge")};
    if (s.objective.nodes.size() != 2) o.fail("bridge", "expected two node names [A, B]");
    if (s.objective.nodes[0] == s.objective.nodes[1]) o.fail("bridge", "the two nodes must differ");
    known("bridge", s.objective.nodes[0]);
    known("bridge", s.objective.nodes[1]);
  }
  o.finish();
}

}  // namespace

Scenario parse_scenario(const std::string& yaml, const std::string& source, const std::vector<Override>& overrides,
                        SurveyFieldCache* survey_cache) {
  detail::Source src{source, {}};
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.line >= 0 ? e.mark.line + 1 : 0, "<yaml>", e.msg);
  }
  if (!root.IsNull() && !root.IsMap()) throw ConfigError(source, 1, "<top>", "expected a mapping of sections");
  for (const Override& o : overrides) {
    detail::apply_override(root, o.path, o.value);
    // Key paths in messages write sequence indices as [i]: nodes.0.position -> nodes[0].position.
    std::string key_path, part;
    std::stringstream parts(o.path);
    while (std::getline(parts, part, '.')) {
      const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
      key_path += index ? "[" + part + "]" : (key_path.empty() ? "" : ".") + part;
    }
    src.overridden[key_path] = "--set " + o.path + "=" + o.value;
  }
  Scenario s;
  s.source = source;
  const MapReader top(root, "", src);
  // Unknown sections first: a misspelt section name is the likeliest mistake, and reading the
  // sections first would report its missing contents instead.
  static const std::set<std::string> kSections = {"seed",  "world", "radio",     "nodes",
                                                  "robot", "taxis", "objective", "success_radius_m"};
  if (root.IsMap())
    for (const auto& kv : root)
      if (!kSections.count(kv.first.Scalar())) top.fail_at(kv.first, kv.first.Scalar(), "unknown key");
  const double seed = top.number("seed", 1.0);
  top.check("seed", seed >= 0.0 && seed == std::floor(seed) && seed < 9.007199254740992e15,
            "must be a non-negative integer");
  s.seed = static_cast<std::uint64_t>(seed);
  read_world(top, s);
  read_radio(top, s);
  read_nodes(top, s);
  if (s.survey) detail::attach_survey_fields(top.map("radio").map("survey"), s, survey_cache);
  read_robot(top, s);
  read_taxis(top, s);
  read_objective(top, s);
  if (s.taxis.algorithm == TaxisSpec::Algorithm::kSearch) {
    if (s.world.dimensions != 2)
      top.map("taxis").fail("algorithm", "search drives a ground robot (world.dimensions: 2); a flying search is not built yet");
    if (s.objective.kind != ObjectiveSpec::Kind::kSeek)
      top.map("taxis").fail("algorithm", "search seeks one node (objective: {seek: NODE}); bridge on the belief is not built yet");
  }
  s.success_radius_m = top.number("success_radius_m", s.success_radius_m);
  top.check("success_radius_m", s.success_radius_m > 0.0, "must be > 0 m");
  top.finish();
  try {
    s.channel.validate();
    s.measurement.validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw ConfigError(source, 0, "<scenario>", e.what());
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "<file>", "cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), file.string(), overrides);
}

Scenario default_scenario(const std::vector<Override>& overrides) {
  return parse_scenario(default_scenario_yaml(), "<built-in default>", overrides);
}

}  // namespace rftaxis::experiment
