// rftaxis simulate: N Monte Carlo episodes of a scenario on T threads; a table or one JSON object.
// Same seed -> bit-identical output for any T. Per-episode rows stream to --episodes as they finish.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "scenario_options.hpp"
#include "simulate_output.hpp"
#include "trajectory_figure.hpp"

namespace rftaxis::cli {
namespace {

struct SimulateOptions {
  ScenarioOptions scenario;
  std::uint64_t runs = 100;
  std::optional<std::uint64_t> seed;
  int threads = 1;
  bool json = false;
  std::string episodes_csv, trajectory_csv, plot_png, belief_frames_dir;
  std::uint64_t episode = 0;
  bool quiet = false;
};

int run_simulate(const SimulateOptions& o) {
  const experiment::Scenario s = o.scenario.load();
  print_ignored_notes(s);
  if (!o.belief_frames_dir.empty() && s.taxis.algorithm != experiment::TaxisSpec::Algorithm::kSearch)
    throw ConfigError(s.source, 0, "--belief-frames", "needs taxis.algorithm: search (the belief is the search's), got " +
                                                          experiment::to_string(s.taxis.algorithm));
  experiment::MonteCarloOptions mc;
  mc.runs = o.runs;
  mc.seed = o.seed.value_or(s.seed);
  mc.threads = o.threads;
  std::ofstream episodes;
  if (!o.episodes_csv.empty()) {
    episodes.open(o.episodes_csv);
    if (!episodes) throw Error("cannot write " + o.episodes_csv);
    write_episode_header(episodes);
    mc.on_result = [&](const experiment::EpisodeResult& r) { write_episode_row(episodes, r); };
  }
  if (!o.quiet)
    mc.on_progress = [](std::uint64_t done, std::uint64_t total) {
      std::cerr << "\rsimulate: " << done << "/" << total << " episodes" << (done == total ? "\n" : "") << std::flush;
    };
  const auto summary = experiment::run_monte_carlo(s, mc);
  if (o.json) {
    std::cout << summary_json(s, mc.seed, summary).dump(2) << "\n";
  } else {
    print_summary_table(std::cout, s, mc.seed, summary);
  }
  if (!o.trajectory_csv.empty() || !o.plot_png.empty() || !o.belief_frames_dir.empty()) {
    experiment::Trace trace;
    trace.keep_belief_frames = !o.belief_frames_dir.empty();
    const auto r = experiment::run_scenario_episode(s, mc.seed, o.episode, &trace);
    if (!o.belief_frames_dir.empty()) {
      const std::size_t n = render_belief_frames(s, trace, o.belief_frames_dir);
      if (!o.quiet) std::cerr << "simulate: " << n << " belief frames in " << o.belief_frames_dir << "\n";
    }
    if (!o.trajectory_csv.empty()) write_trace_csv(o.trajectory_csv, s, trace);
    if (!o.plot_png.empty()) render_trajectory(s, mc.seed, o.episode, trace, r, o.plot_png);
  }
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand("simulate", "Monte Carlo episodes of a scenario: success, error, path, packets");
  opts->scenario.add_to(*sub);
  sub->add_option("--runs", opts->runs, "Episodes")->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100000000}))->capture_default_str();
  sub->add_option("--seed", opts->seed, "Master seed (default: the scenario's seed)");
  sub->add_option("--threads", opts->threads, "Worker threads (results identical for any value)")->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_flag("--json", opts->json, "Print one JSON object instead of the table");
  sub->add_option("--episodes", opts->episodes_csv, "Write one CSV row per episode as they finish");
  sub->add_option("--trajectory", opts->trajectory_csv, "Write the full trace of one episode (see --episode) as CSV");
  sub->add_option("--plot", opts->plot_png, "Draw that episode's trajectory over the field (PNG/SVG/PDF)");
  sub->add_option("--belief-frames", opts->belief_frames_dir,
                  "search: write the belief at each decision of that episode as PNGs into DIR");
  sub->add_option("--episode", opts->episode, "Which episode --trajectory/--plot show")->capture_default_str();
  sub->add_flag("--quiet", opts->quiet, "No progress on stderr");
  sub->callback([opts, &exit_code] { exit_code = run_simulate(*opts); });
}

}  // namespace rftaxis::cli
