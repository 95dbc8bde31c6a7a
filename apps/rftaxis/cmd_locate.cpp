// rftaxis locate: where is the node? The belief of locate/ (grid x heights, unknown log-distance law,
// walls of the floor plan) run on a recorded drive in the survey format, for every node it heard; the
// free log-distance fit beside it as the baseline. With --simulate N, the honesty check instead: N drives
// simulated in the scenario's worlds, each located, coverage of the credible regions reported.
// docs/locate.md has the model, the outputs and the numbers on the Kolakowski flat.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/locate_run.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/io/survey_csv.hpp"
#include "rftaxis/plot/figure.hpp"
#include "scenario_options.hpp"

namespace rftaxis::cli {
namespace {

struct LocateCliOptions {
  std::string survey;
  ScenarioOptions scenario;
  bool scenario_given = false;
  std::string bounds;  // X0,Y0,X1,Y1
  double margin_m = 3.0;
  std::vector<std::string> nodes;
  std::string truth_file;
  std::string heights = "0:3:0.5";
  locate::LocateOptions locate;
  double curve_step_m = 2.0;
  bool json = false, figures = true;
  std::string out;
  // --simulate
  std::size_t simulate = 0;
  std::uint64_t first_episode = 0;
  double path_m = 30.0;
  bool random_node = false;
};

// Option names of LocateOptions::validate as the command's flags.
[[noreturn]] void rethrow_as_flag(const ConfigError& e) {
  static const std::map<std::string, std::string> flags = {{"grid_m", "--grid"},   {"heights_m", "--heights"},
                                                           {"bin_m", "--bin"},     {"radius_m", "--radius"},
                                                           {"weight", "--weight"}, {"correlation_m", "--correlation"}};
  const auto it = flags.find(e.key());
  if (e.file() == "<locate options>")
    throw ConfigError("<command line>", 0, it != flags.end() ? it->second : e.key(), e.reason());
  throw e;
}

std::vector<double> parse_numbers(const std::string& text, char sep, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string cell;
  while (std::getline(ss, cell, sep)) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(cell, &used));
      if (used != cell.size() || !std::isfinite(v.back())) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      throw ConfigError("<command line>", 0, flag, "not a number: '" + cell + "' in '" + text + "'");
    }
  }
  return v;
}

// "A:B:STEP" (inclusive) or "h1,h2,...".
std::vector<double> parse_heights(const std::string& text) {
  if (text.find(':') == std::string::npos) return parse_numbers(text, ',', "--heights");
  const auto v = parse_numbers(text, ':', "--heights");
  if (v.size() != 3 || !(v[2] > 0.0) || v[1] < v[0])
    throw ConfigError("<command line>", 0, "--heights",
                      "expected FROM:TO:STEP with STEP > 0 and TO >= FROM, got '" + text + "'");
  const double count = std::floor((v[1] - v[0]) / v[2] + 1e-9) + 1.0;
  if (count > 64)
    throw ConfigError("<command line>", 0, "--heights",
                      "at most 64 heights, '" + text + "' gives " + std::to_string(static_cast<long>(count)));
  std::vector<double> h;
  for (int i = 0; i < static_cast<int>(count); ++i) h.push_back(v[0] + i * v[2]);
  return h;
}

void posterior_figure(const experiment::NodeLocation& n, const experiment::LocateFloor& floor,
                      const std::vector<locate::PathReading>& readings, const std::optional<Vec3>& truth,
                      const std::filesystem::path& image) {
  const locate::Posterior& p = n.posterior;
  const auto& g = p.grid;
  plot::Heatmap m;
  m.title = "where is " + n.name + "? posterior (log10 of probability per m^2); white: 90 % region's edge";
  m.cblabel = "log10 p [1/m^2]";
  m.x0 = g.origin_m.x() + 0.5 * g.resolution_m, m.y0 = g.origin_m.y() + 0.5 * g.resolution_m;
  m.dx = m.dy = g.resolution_m;
  m.nx = g.width, m.ny = g.height;
  const double area = g.resolution_m * g.resolution_m;
  double top = 0.0;
  for (double v : p.cell_probability) top = std::max(top, v);
  for (double v : p.cell_probability) m.values.push_back(std::log10(std::max(v, top * 1e-6) / area));
  for (const auto& w : floor.walls) m.obstacles.push_back({w.from, w.to});
  plot::Series path;
  path.title = "drive";
  path.style = "lines";
  path.spec = "lw 1 lc rgb '#444444'";
  for (const auto& r : readings) path.x.push_back(r.position.x()), path.y.push_back(r.position.y());
  m.paths.push_back(path);
  plot::Series edge;
  edge.title = "90 % region";
  edge.style = "points";
  edge.spec = "pt 7 ps 0.3 lc rgb 'white'";
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const bool in = p.cell_probability[g.linear({ix, iy})] >= n.r90.threshold;
      if (!in) continue;
      bool boundary = false;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const world::CellIndex c{ix + dx, iy + dy};
        boundary = boundary || !g.contains(c) || p.cell_probability[g.linear(c)] < n.r90.threshold;
      }
      if (boundary) {
        const Vec2 c = g.centre_of({ix, iy});
        edge.x.push_back(c.x()), edge.y.push_back(c.y());
      }
    }
  m.paths.push_back(edge);
  m.markers.push_back({n.estimate_m.head<2>(), "estimate", "pt 1 ps 3 lw 3 lc rgb 'cyan'"});
  m.markers.push_back({n.baseline.position_m, "free fit", "pt 6 ps 2 lw 2 lc rgb 'orange'"});
  if (truth) m.markers.push_back({truth->head<2>(), "truth", "pt 2 ps 3 lw 3 lc rgb 'red'"});
  plot::render(m, image);
}

void curve_figure(const experiment::NodeLocation& n, const std::filesystem::path& image) {
  plot::XYPlot f;
  f.title = n.name + ": error and 90 % radius against the drive's first metres";
  f.xlabel = "path used [m]";
  f.ylabel = "[m]";
  plot::Series r90{"90 % radius", {}, {}, "linespoints", "lw 2 lc rgb '#1f77b4'"};
  plot::Series err{"error of the estimate", {}, {}, "linespoints", "lw 2 lc rgb '#d62728'"};
  for (const auto& c : n.curve) {
    r90.x.push_back(c.path_m), r90.y.push_back(c.r90_m);
    if (c.error_m >= 0.0) err.x.push_back(c.path_m), err.y.push_back(c.error_m);
  }
  f.series.push_back(r90);
  if (!err.x.empty()) f.series.push_back(err);
  plot::render(f, image);
}

int run_simulate(const LocateCliOptions& o, const experiment::Scenario& s) {
  experiment::NodeDraw draw;
  draw.random = o.random_node;
  const auto rows = experiment::locate_check(s, o.first_episode, o.simulate, o.path_m, draw, o.locate);
  std::size_t in50 = 0, in90 = 0, within = 0, used = 0;
  experiment::Quantiles err, base, r90;
  double p_within = 0.0;
  for (const auto& r : rows) {
    if (r.readings == 0) continue;
    ++used;
    in50 += r.inside_50, in90 += r.inside_90, within += r.within_radius;
    err.add(r.error_m), base.add(r.baseline_error_m), r90.add(r.r90_m);
    p_within += r.p_within_radius;
  }
  const auto median = [](const experiment::Quantiles& q) { return q.count() > 0 ? q.median() : 0.0; };
  const double n = static_cast<double>(std::max<std::size_t>(used, 1));
  nlohmann::json j = {{"scenario", s.source},
                      {"episodes", rows.size()},
                      {"located", used},
                      {"first_episode", o.first_episode},
                      {"path_m", o.path_m},
                      {"random_node", o.random_node},
                      {"inside_50", static_cast<double>(in50) / n},
                      {"inside_90", static_cast<double>(in90) / n},
                      {"within_radius", static_cast<double>(within) / n},
                      {"mean_p_within_radius", p_within / n},
                      {"median_error_m", median(err)},
                      {"median_baseline_error_m", median(base)},
                      {"median_r90_m", median(r90)}};
  nlohmann::json per = nlohmann::json::array();
  for (const auto& r : rows)
    per.push_back({{"episode", r.episode},
                   {"error_m", r.error_m},
                   {"baseline_error_m", r.baseline_error_m},
                   {"r50_m", r.r50_m},
                   {"r90_m", r.r90_m},
                   {"inside_50", r.inside_50},
                   {"inside_90", r.inside_90},
                   {"p_within_radius", r.p_within_radius},
                   {"readings", r.readings},
                   {"bins", r.bins}});
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    std::ofstream(std::filesystem::path(o.out) / "locate_check.json")
        << nlohmann::json{{"summary", j}, {"episodes", per}}.dump(2) << "\n";
  }
  if (o.json) {
    std::cout << nlohmann::json{{"summary", j}, {"episodes", per}}.dump(2) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(3) << s.source << ": " << used << " drives of " << o.path_m
            << " m located\n  inside 50 % region: " << static_cast<double>(in50) / n
            << "\n  inside 90 % region: " << static_cast<double>(in90) / n << "\n  within " << o.locate.radius_m
            << " m: " << static_cast<double>(within) / n << " (mean stated P " << p_within / n << ")\n  median error "
            << median(err) << " m (free fit " << median(base) << " m), median 90 % radius " << median(r90) << " m\n";
  return 0;
}

int run_locate(LocateCliOptions o) {
  o.locate.heights_m = parse_heights(o.heights);
  try {
    o.locate.validate();
  } catch (const ConfigError& e) {
    rethrow_as_flag(e);
  }
  std::optional<experiment::Scenario> scenario;
  if (o.scenario_given) scenario = o.scenario.load();
  if (o.simulate > 0) {
    if (!scenario) throw ConfigError("<command line>", 0, "--simulate", "needs --scenario (the worlds to drive in)");
    try {
      return run_simulate(o, *scenario);
    } catch (const ConfigError& e) {
      rethrow_as_flag(e);
    }
  }
  if (o.survey.empty())
    throw ConfigError("<command line>", 0, "survey", "give a survey CSV (or --simulate N with --scenario)");
  experiment::LocateRequest q;
  q.survey = o.survey;
  q.scenario = scenario;
  if (!o.bounds.empty()) {
    const auto b = parse_numbers(o.bounds, ',', "--bounds");
    if (b.size() != 4)
      throw ConfigError("<command line>", 0, "--bounds", "expected X0,Y0,X1,Y1, got '" + o.bounds + "'");
    q.bounds = std::array<double, 4>{b[0], b[1], b[2], b[3]};
  }
  q.margin_m = o.margin_m;
  q.nodes = o.nodes;
  if (!o.truth_file.empty()) q.truth = o.truth_file;
  q.options = o.locate;
  q.curve_step_m = o.curve_step_m;
  experiment::LocateReport report;
  try {
    report = experiment::run_locate(q);
  } catch (const ConfigError& e) {
    rethrow_as_flag(e);
  }
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    std::ofstream(std::filesystem::path(o.out) / "locate.json") << report.json.dump(2) << "\n";
    if (o.figures)
      for (std::size_t i = 0; i < report.nodes.size(); ++i) {
        const auto& n = report.nodes[i];
        const auto t = report.truth.find(n.name);
        const std::optional<Vec3> truth = t == report.truth.end() ? std::nullopt : std::optional<Vec3>(t->second);
        posterior_figure(n, report.floor, report.drives[i].readings, truth,
                         std::filesystem::path(o.out) / ("posterior_" + n.name + ".png"));
        if (!n.curve.empty()) curve_figure(n, std::filesystem::path(o.out) / ("curve_" + n.name + ".png"));
      }
  }
  if (o.json) {
    std::cout << report.json.dump(2) << "\n";
    return 0;
  }
  std::cout << std::fixed << std::setprecision(2);
  std::cout << "node        readings bins  estimate [m]      height [m]   r50 [m] r90 [m]  P(<" << o.locate.radius_m
            << " m)  free fit [m]";
  if (!report.truth.empty()) std::cout << "   error [m] in90  free-fit error [m]";
  std::cout << "\n";
  for (const auto& n : report.nodes) {
    std::cout << std::left << std::setw(12) << n.name << std::right << std::setw(8) << n.readings << std::setw(5)
              << n.bins << "  (" << std::setw(5) << n.estimate_m.x() << ", " << std::setw(5) << n.estimate_m.y()
              << ")  " << std::setw(4) << n.height_mean_m << " +- " << std::setw(4) << n.height_sd_m << std::setw(8)
              << n.r50.radius_m << std::setw(8) << n.r90.radius_m << std::setw(10) << n.p_within_radius << "  ("
              << std::setw(5) << n.baseline.position_m.x() << ", " << std::setw(5) << n.baseline.position_m.y() << ")";
    const auto t = report.truth.find(n.name);
    if (t != report.truth.end()) {
      const Vec2 p = t->second.head<2>();
      std::cout << std::setw(11) << (n.estimate_m.head<2>() - p).norm() << "  "
                << (n.posterior.inside(n.r90, p) ? "yes " : "no  ") << std::setw(12)
                << (n.baseline.position_m - p).norm();
    }
    std::cout << "\n";
  }
  return 0;
}

}  // namespace

void add_locate_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<LocateCliOptions>();
  auto* sub = app.add_subcommand(
      "locate",
      "Where is the node? A posterior from a recorded drive (survey CSV), the floor plan and an unknown radio law");
  sub->add_option("survey", o->survey, "Survey CSV of the drive: x_m,y_m[,z_m],node,rssi_dbm[,time_s]")
      ->check(CLI::ExistingFile);
  auto* sc = sub->add_option("--scenario", o->scenario.file,
                             "Scenario giving the floor plan: world.bounds, walls, map (never its nodes)")
                 ->check(CLI::ExistingFile);
  sub->add_option("--set", o->scenario.sets, "Override a scenario key: key.path=value (repeatable)");
  sub->add_option(
      "--bounds", o->bounds,
      "The grid's extent X0,Y0,X1,Y1 [m] (default: the scenario's bounds, else the drive's extent + --margin)");
  sub->add_option("--margin", o->margin_m, "Without a scenario or --bounds: metres added around the drive's extent")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--node", o->nodes, "Locate this node (repeatable; default: every node of the survey)");
  sub->add_option("--nodes", o->truth_file, "True node positions CSV node,x_m,y_m[,z_m]: for scoring only")
      ->check(CLI::ExistingFile);
  sub->add_option("--grid", o->locate.grid_m, "Cell edge of the position grid [m]")->capture_default_str();
  sub->add_option("--heights", o->heights,
                  "Node height hypotheses above the receiver's antenna [m]: FROM:TO:STEP or a list h1,h2")
      ->capture_default_str();
  sub->add_option("--bin", o->locate.bin_m, "Path length per bin of readings [m] (0: every reading its own)")
      ->capture_default_str();
  sub->add_option("--correlation", o->locate.correlation_m,
                  "The shadowing correlation distance the robot assumes [m]: the bins count N_eff = N^2 / sum "
                  "exp(-d_ij / correlation) (0: N)")
      ->capture_default_str();
  sub->add_option("--weight", o->locate.weight,
                  "A fixed weight w in (0, 1] of each bin's likelihood (0: N_eff / N from --correlation)")
      ->capture_default_str();
  sub->add_option("--radius", o->locate.radius_m, "Report P(node within this radius of the estimate) [m]")
      ->capture_default_str();
  sub->add_option("--curve-step", o->curve_step_m,
                  "Error and 90 % radius every this many metres of the drive (0: no curve)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--simulate", o->simulate,
                  "Instead: N drives simulated in the scenario's worlds, located; credible-region coverage")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  sub->add_option("--first-episode", o->first_episode, "--simulate: the first episode (world) index")
      ->capture_default_str();
  sub->add_option("--path", o->path_m, "--simulate: metres driven per drive")
      ->check(CLI::Range(1.0, 100000.0))
      ->capture_default_str();
  sub->add_flag("--random-node", o->random_node,
                "--simulate: draw the node anywhere in the bounds, at a random height and pattern, per episode");
  sub->add_option("--out", o->out, "Directory for locate.json and the figures");
  sub->add_flag(
      "--no-figures", [o](std::int64_t) { o->figures = false; }, "Skip the figures (no gnuplot needed)");
  sub->add_flag("--json", o->json, "Print the JSON report instead of the table");
  sub->callback([o, sc, &exit_code] {
    o->scenario_given = sc->count() > 0;
    exit_code = run_locate(*o);
  });
}

}  // namespace rftaxis::cli
