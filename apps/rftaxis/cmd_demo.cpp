// rftaxis demo: the README's main job on the built-in default scenario (no files needed).
// Writes into --out: the field heatmap, the fading line profile (the paper's Fig. 1), and one
// taxis episode's trajectory over the field (trajectory.png, trajectory.csv), and the same world
// with continuous taxis (trajectory_continuous.png); then continuous taxis in the Kolakowski flat, a
// map_server floor plan (examples/flat.yaml: trajectory_flat.png), and the belief search there
// (trajectory_flat_search.png, its final belief under the path).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "data_root.hpp"
#include "rftaxis/core/error.hpp"
#include "field_figures.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "scenario_options.hpp"
#include "simulate_output.hpp"
#include "trajectory_figure.hpp"

namespace rftaxis::cli {
namespace {

struct DemoOptions {
  ScenarioOptions scenario;
  std::string out = "out";
};

int run_demo(const DemoOptions& o) {
  const experiment::Scenario s = o.scenario.load();
  // Every picture shows the world of episode 0, the one the demo's robots drive in.
  const auto channel = experiment::episode_channel(s, s.seed, 0);
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  std::cerr << "demo: scenario " << s.source << ", " << channel.node_count() << " node(s), "
            << s.channel.walls.size() << " wall(s)\n";
  std::vector<std::uint32_t> all;
  for (std::uint32_t i = 0; i < channel.node_count(); ++i) all.push_back(i);
  int nx = 0, ny = 0;
  const auto grid = experiment::grid_points(s.world, 0.1, s.robot.start.z(), &nx, &ny);
  const auto grid_rows = experiment::survey(channel, s.measurement, grid, all, false, 0);
  render_field_heatmap(s, channel, grid_rows, all, nx, ny, 0.1, false, dir / "field_mean.png");
  std::cerr << "demo: wrote " << (dir / "field_mean.png").string() << "\n";

  // A 3 m line from the robot's start towards the first node, every lambda/10.
  const auto target = static_cast<std::uint32_t>(*channel.find_node(s.objective.nodes.front()));
  const Vec3 a = s.robot.start;
  const Vec3 b = a + 3.0 * (channel.node(target).position - a).normalized();
  const auto line = experiment::line_points(a, b, channel.wavelength_m() / 10.0);
  const auto rows = experiment::survey(channel, s.measurement, line, {target}, true, experiment::episode_stream_seed(s.seed, 0, Stream::kSensor));
  std::ofstream csv(dir / "fading_line.csv");
  experiment::write_csv(csv, channel, rows, s.world.dimensions, true);
  render_line_profile(channel, rows, target, a, 4.0 * channel.wavelength_m(), dir / "fading_line.png");
  std::cerr << "demo: wrote " << (dir / "fading_line.png").string() << " and fading_line.csv\n";
  // One taxis episode with the scenario's algorithm, its trace and its picture.
  print_ignored_notes(s);
  experiment::Trace trace;
  const auto r = experiment::run_scenario_episode(s, s.seed, 0, &trace);
  write_trace_csv((dir / "trajectory.csv").string(), s, trace);
  render_trajectory(s, s.seed, 0, trace, r, dir / "trajectory.png");
  std::cerr << "demo: " << algorithm_label(s) << " episode: final error " << r.final_error_m << " m after "
            << r.path_length_m << " m of path, " << r.packets << " packets, " << r.time_s << " s -> "
            << (dir / "trajectory.png").string() << "\n";
  // The same world with continuous taxis (docs/continuous.md), for comparison.
  if (s.taxis.algorithm != experiment::TaxisSpec::Algorithm::kContinuous) {
    experiment::Scenario c = s;
    c.taxis.algorithm = experiment::TaxisSpec::Algorithm::kContinuous;
    experiment::Trace ct;
    const auto rc = experiment::run_scenario_episode(c, c.seed, 0, &ct);
    render_trajectory(c, c.seed, 0, ct, rc, dir / "trajectory_continuous.png");
    std::cerr << "demo: continuous episode on the same world: final error " << rc.final_error_m << " m after "
              << rc.path_length_m << " m of path, " << rc.time_s << " s -> "
              << (dir / "trajectory_continuous.png").string() << "\n";
  }
  // A floor-plan map: the flat (found beside the binary or in the source tree).
  std::string flat_picture;
  try {
    const auto root = find_data_root("examples/flat.yaml", "demo");
    const experiment::Scenario f = experiment::load_scenario(root / "examples/flat.yaml");
    experiment::Trace ft;
    const auto rf = experiment::run_scenario_episode(f, f.seed, 0, &ft);
    render_trajectory(f, f.seed, 0, ft, rf, dir / "trajectory_flat.png");
    flat_picture = ", trajectory_flat.png";
    std::cerr << "demo: the flat (map " << f.world.map_file << "), " << algorithm_label(f) << ": final error "
              << rf.final_error_m << " m after " << rf.path_length_m << " m of path, " << rf.contacts
              << " contacts -> " << (dir / "trajectory_flat.png").string() << "\n";
    // The same flat with the belief search (docs/search.md): the final belief under the path.
    const experiment::Scenario fs = experiment::load_scenario(root / "examples/flat.yaml", {{"taxis.algorithm", "search"}});
    experiment::Trace st;
    const auto rs = experiment::run_scenario_episode(fs, fs.seed, 0, &st);
    render_trajectory(fs, fs.seed, 0, st, rs, dir / "trajectory_flat_search.png");
    flat_picture += ", trajectory_flat_search.png";
    std::cerr << "demo: the flat, search: final error " << rs.final_error_m << " m after " << rs.path_length_m
              << " m of path, " << (rs.arrived ? "declared" : "not sure") << " ("
              << rs.termination << ") -> " << (dir / "trajectory_flat_search.png").string() << "\n";
  } catch (const ConfigError& e) {
    std::cerr << "demo: skipping the flat: " << e.what() << "\n";
  }
  std::cout << "demo done: pictures in " << dir.string()
            << "/ (field_mean.png, fading_line.png, trajectory.png, trajectory_continuous.png" << flat_picture << ")\n";
  return 0;
}

}  // namespace

void add_demo_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<DemoOptions>();
  auto* sub = app.add_subcommand("demo", "The main job on the built-in default scenario: field pictures + a taxis run");
  opts->scenario.add_to(*sub);
  sub->add_option("--out", opts->out, "Output directory")->capture_default_str();
  sub->callback([opts, &exit_code] { exit_code = run_demo(*opts); });
}

}  // namespace rftaxis::cli
