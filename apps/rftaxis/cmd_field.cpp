// rftaxis field: sample the radio field of a scenario along a line, on a grid or at listed points;
// write CSV and a picture (heatmap with walls and nodes, or signal along the line with its
// smoothed curve: the paper's small-scale fading figure).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "field_figures.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "scenario_options.hpp"

namespace rftaxis::cli {
namespace {

struct FieldOptions {
  ScenarioOptions scenario;
  std::string line;    // "x0,y0[,z0]:x1,y1[,z1]"
  std::string points;  // CSV file
  bool grid = false;
  double spacing_m = 0.0;     // line spacing; 0 = lambda / 10
  double resolution_m = 0.1;  // grid
  double z_m = -1.0;          // 3D grid height; < 0 = robot start height
  double smooth_m = 0.0;      // line smoothing window; 0 = 4 lambda
  bool measured = false;
  bool fading = false;  // heatmap of received_dbm instead of mean_dbm
  std::vector<std::string> nodes;
  std::string out = "out/field";
  std::uint64_t episode = 0;  // the world of this episode of the scenario's seed
};

Vec3 parse_point(const std::string& text, int dims) {
  std::stringstream ss(text);
  std::string cell;
  std::vector<double> v;
  while (std::getline(ss, cell, ',')) {
    try {
      v.push_back(std::stod(cell));
    } catch (const std::exception&) {
      throw ConfigError("--line", 0, "--line", "not a number: '" + cell + "'");
    }
  }
  if (static_cast<int>(v.size()) != dims)
    throw ConfigError("--line", 0, "--line", "expected " + std::to_string(dims) + " coordinates per end, got '" + text + "'");
  return Vec3(v[0], v[1], dims == 3 ? v[2] : 0.0);
}

int run_field(const FieldOptions& o) {
  const experiment::Scenario s = o.scenario.load();
  for (const auto& note : s.notes) std::cerr << "note: " << note << "\n";  // the field a node gets
  // The same world episode `episode` of `simulate --seed <scenario seed>` drives in.
  const auto channel = experiment::episode_channel(s, s.seed, o.episode);
  const int dims = s.world.dimensions;
  std::vector<std::uint32_t> nodes;
  for (const auto& name : o.nodes) {
    const auto i = channel.find_node(name);
    if (!i) throw ConfigError(s.source, 0, "--node", "unknown node '" + name + "'");
    nodes.push_back(static_cast<std::uint32_t>(*i));
  }
  if (nodes.empty())
    for (std::uint32_t i = 0; i < channel.node_count(); ++i) nodes.push_back(i);

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  const std::uint64_t sensor_seed = experiment::episode_stream_seed(s.seed, o.episode, Stream::kSensor);
  const int modes = !o.line.empty() + !o.points.empty() + o.grid;
  if (modes > 1) throw ConfigError("<command line>", 0, "--line/--grid/--points", "give at most one sampling mode");

  if (!o.line.empty()) {
    const auto colon = o.line.find(':');
    if (colon == std::string::npos) throw ConfigError("--line", 0, "--line", "expected FROM:TO, e.g. 2,3:12,3");
    const Vec3 a = parse_point(o.line.substr(0, colon), dims), b = parse_point(o.line.substr(colon + 1), dims);
    const double spacing = o.spacing_m > 0 ? o.spacing_m : channel.wavelength_m() / 10.0;
    const auto pts = experiment::line_points(a, b, spacing);
    const auto rows = experiment::survey(channel, s.measurement, pts, nodes, true, sensor_seed);
    std::ofstream csv(dir / "field_line.csv");
    experiment::write_csv(csv, channel, rows, dims, true);
    const double smooth = o.smooth_m > 0 ? o.smooth_m : 4.0 * channel.wavelength_m();
    render_line_profile(channel, rows, nodes.front(), a, smooth, dir / "field_line.png");
    std::cout << "wrote " << (dir / "field_line.csv").string() << " (" << rows.size() << " rows) and "
              << (dir / "field_line.png").string() << "\n";
    return 0;
  }
  if (!o.points.empty()) {
    const auto pts = experiment::read_points_csv(o.points, dims);
    const auto rows = experiment::survey(channel, s.measurement, pts, nodes, o.measured, sensor_seed);
    std::ofstream csv(dir / "field_points.csv");
    experiment::write_csv(csv, channel, rows, dims, o.measured);
    std::cout << "wrote " << (dir / "field_points.csv").string() << " (" << rows.size() << " rows)\n";
    return 0;
  }
  int nx = 0, ny = 0;
  const double z = o.z_m >= 0 ? o.z_m : s.robot.start.z();
  const auto pts = experiment::grid_points(s.world, o.resolution_m, z, &nx, &ny);
  const auto rows = experiment::survey(channel, s.measurement, pts, nodes, o.measured, sensor_seed);
  std::ofstream csv(dir / "field_grid.csv");
  experiment::write_csv(csv, channel, rows, dims, o.measured);
  render_field_heatmap(s, channel, rows, nodes, nx, ny, o.resolution_m, o.fading, dir / "field_grid.png");
  std::cout << "wrote " << (dir / "field_grid.csv").string() << " (" << rows.size() << " rows) and "
            << (dir / "field_grid.png").string() << "\n";
  return 0;
}

}  // namespace

void add_field_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<FieldOptions>();
  auto* sub = app.add_subcommand("field", "Sample the radio field: line, grid (default) or points; CSV + PNG");
  opts->scenario.add_to(*sub);
  sub->add_option("--line", opts->line, "Sample along a line FROM:TO, e.g. 2,3:12,3 (x,y[,z] in m)");
  sub->add_flag("--grid", opts->grid, "Sample a grid over the world bounds (default)");
  sub->add_option("--points", opts->points, "Sample at the points of a CSV file (x,y[,z])")->check(CLI::ExistingFile);
  sub->add_option("--spacing", opts->spacing_m, "Line spacing [m] (default lambda/10)")->check(CLI::PositiveNumber);
  sub->add_option("--resolution", opts->resolution_m, "Grid spacing [m]")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--z", opts->z_m, "Grid height in a 3D world [m] (default: robot start height)");
  sub->add_option("--smooth", opts->smooth_m, "Smoothing window along the line [m] (default 4 lambda)");
  sub->add_flag("--measured", opts->measured, "Add one simulated reading per point (measured_dbm; always on for --line)");
  sub->add_flag("--fading", opts->fading, "Heatmap of the received field with fading instead of the mean field");
  sub->add_option("--node", opts->nodes, "Only these nodes (repeatable; default all)");
  sub->add_option("--episode", opts->episode,
                  "Episode whose world to sample (the world simulate's episode K sees with the scenario's seed)")
      ->capture_default_str();
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->callback([opts, &exit_code] { exit_code = run_field(*opts); });
}

}  // namespace rftaxis::cli
