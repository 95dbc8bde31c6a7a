// rftaxis calibrate: fit the radio model to a measured survey (docs/calibrate.md). Reads a tidy
// survey CSV (x_m,y_m[,z_m],node,rssi_dbm[,time_s]) and the node positions (--node, --nodes or a
// scenario's nodes); writes calibration.json, radio.yaml (a radio: block and nodes: list that
// --scenario accepts) and the figures; prints the per-node and pooled tables. With --test, also
// predicts a held-out survey (law alone, law + kriging).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "calibrate_report.hpp"
#include "commands.hpp"
#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/held_out.hpp"
#include "rftaxis/calibrate/maximum.hpp"
#include "rftaxis/calibrate/radio_block.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/io/survey_csv.hpp"
#include "scenario_options.hpp"

namespace rftaxis::cli {
namespace {

struct CalibrateOptions {
  std::string survey;
  std::vector<std::string> node_args;  // NAME=x,y[,z]
  std::string nodes_file;
  ScenarioOptions scenario;
  std::string test;
  std::string out = "out/calibrate";
  calibrate::CalibrationOptions fit;
  std::size_t min_readings = calibrate::kMinReadingsPerNode;
  int neighbours = 32;
  bool figures = true, json = false, global = false, maximum = true;
};

io::NodePosition parse_node_arg(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--node", 0, "--node", "expected NAME=x,y[,z], got '" + text + "'");
  io::NodePosition n;
  n.name = text.substr(0, eq);
  if (!io::valid_node_name(n.name)) throw ConfigError("--node", 0, "--node", "bad node name '" + n.name + "'");
  std::stringstream ss(text.substr(eq + 1));
  std::string cell;
  std::vector<double> v;
  while (std::getline(ss, cell, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(cell, &used));
      if (used != cell.size() || !std::isfinite(v.back())) throw std::invalid_argument(cell);
    } catch (const std::exception&) {
      throw ConfigError("--node", 0, "--node", "not a number: '" + cell + "' in '" + text + "'");
    }
  }
  if (v.size() != 2 && v.size() != 3) throw ConfigError("--node", 0, "--node", "expected 2 or 3 coordinates in '" + text + "'");
  n.position = Vec3(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
  return n;
}

int run_calibrate(const CalibrateOptions& o) {
  const io::SurveyCsv csv = io::read_survey_csv(o.survey);
  std::optional<experiment::Scenario> scenario;
  if (!o.scenario.file.empty()) scenario = o.scenario.load();
  // Node positions: --node first, then --nodes, then the scenario's nodes. A node given a position
  // explicitly (--node, --nodes) must have readings; a scenario may name nodes the survey lacks.
  std::vector<io::NodePosition> positions;
  std::vector<std::string> sources;
  auto add = [&](const io::NodePosition& p, const std::string& source) {
    for (const auto& q : positions)
      if (q.name == p.name) return;
    positions.push_back(p);
    sources.push_back(source);
  };
  for (const auto& a : o.node_args) add(parse_node_arg(a), "--node");
  if (!o.nodes_file.empty())
    for (const auto& p : io::read_node_positions_csv(o.nodes_file)) add(p, o.nodes_file);
  if (scenario)
    for (const auto& n : scenario->channel.nodes) add({n.name, n.position, 0}, scenario->source);
  std::vector<io::NodePosition> used;
  std::string positions_source = sources.empty() ? "--node" : sources.front();
  for (const auto& name : csv.nodes)
    for (const auto& p : positions)
      if (p.name == name) used.push_back(p);
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (sources[i] != (scenario ? scenario->source : "") &&
        std::find(csv.nodes.begin(), csv.nodes.end(), positions[i].name) == csv.nodes.end())
      throw ConfigError(sources[i], positions[i].line, "node", "node '" + positions[i].name + "' has no readings in " + csv.file);
  if (scenario)
    for (const auto& r : csv.rows)
      if (!scenario->world.contains(scenario->world.dimensions == 3 ? r.position : Vec3(r.position.x(), r.position.y(), 0.0)))
        throw ConfigError(csv.file, r.line, "x_m", "reading outside world.bounds of " + scenario->source);
  const calibrate::Survey survey = calibrate::make_survey(csv, used, positions_source, o.min_readings);
  std::cerr << "calibrate: " << survey.readings() << " readings of " << survey.nodes.size() << " nodes at " << survey.stops
            << " stops (" << csv.skipped_empty_rssi << " empty rssi_dbm cells skipped)\n";
  const calibrate::Calibration c = calibrate::calibrate(survey, o.fit);

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  nlohmann::json j = calibration_json(c);
  j["survey"]["skipped_empty_rssi"] = csv.skipped_empty_rssi;
  calibrate::RadioBlockOptions rb;
  rb.dimensions = scenario ? scenario->world.dimensions : 2;
  rb.frequency_hz = scenario ? scenario->channel.frequency_hz : 2.4e9;
  double height = 0.0, weakest = 0.0;
  std::size_t count = 0;
  for (const auto& n : survey.nodes)
    for (const auto& r : n.readings) height += std::abs(n.position.z() - r.position.z()), ++count, weakest = std::min(weakest, r.rssi_dbm);
  rb.mean_height_m = count ? height / static_cast<double>(count) : 0.0;
  rb.min_rssi_dbm = weakest;
  // Nodes above (or below) the readings: the block carries their heights and antenna patterns, so
  // the synthetic model puts the maximum where the survey saw it (docs/calibrate.md).
  std::optional<calibrate::PatternLaw> pattern;
  if (rb.mean_height_m > 0.0) {
    pattern = calibrate::fit_pattern_law(survey, o.fit.law);
    rb.pattern = &*pattern;
    j["pattern_law"] = {{"exponent", pattern->exponent}, {"p0_dbm", pattern->p0_dbm}, {"q", pattern->q},
                        {"height_m", pattern->height_m}, {"residual_sd_db", pattern->residual_sd_db}};
  }
  {
    std::ofstream y(dir / "radio.yaml");
    y << calibrate::radio_block_yaml(c, rb);
  }
  std::vector<calibrate::HeldOutRow> held;
  if (!o.test.empty()) {
    const calibrate::Survey test = calibrate::make_survey(io::read_survey_csv(o.test), used, positions_source, 1);
    radio::KrigingOptions ko;
    ko.neighbours = o.neighbours;
    held = calibrate::held_out_prediction(c, survey, test, ko, o.global);
    j["held_out"] = {{"source", o.test}, {"neighbours", o.neighbours}, {"nodes", held_out_json(held)}};
  }
  std::vector<calibrate::MaximumAnalysis> maxima;
  if (o.maximum) {
    maxima = calibrate::where_is_the_maximum(c, survey);
    j["maximum"] = maximum_json(maxima);
  }
  {
    std::ofstream jf(dir / "calibration.json");
    jf << j.dump(2) << "\n";
  }
  if (o.figures) {
    render_calibration_figures(c, survey, scenario ? &*scenario : nullptr, dir);
    if (!maxima.empty()) render_elevation_figure(maxima, dir);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    print_calibration_table(std::cout, c);
    if (!maxima.empty()) {
      std::cout << "\n## Where is the maximum? (strongest 1 % of the readings; law with an elevation pattern cos^q)\n\n";
      print_maximum_table(std::cout, maxima);
    }
    if (!held.empty()) {
      std::cout << "\n## Held-out prediction (" << o.test << ")\n\n";
      print_held_out_table(std::cout, held);
    }
  }
  std::cerr << "calibrate: wrote " << (dir / "calibration.json").string() << ", " << (dir / "radio.yaml").string()
            << (o.figures ? " and the figures" : "") << "\n";
  return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* sub = app.add_subcommand("calibrate", "Fit the radio model to a measured survey (tidy CSV): law, semivariogram, intervals");
  sub->add_option("survey", o->survey, "Survey CSV: x_m,y_m[,z_m],node,rssi_dbm[,time_s]")->required()->check(CLI::ExistingFile);
  sub->add_option("--node", o->node_args, "A node's position NAME=x,y[,z] in m (repeatable)");
  sub->add_option("--nodes", o->nodes_file, "Node positions CSV: node,x_m,y_m[,z_m]")->check(CLI::ExistingFile);
  o->scenario.add_to(*sub);
  sub->add_option("--test", o->test, "A held-out survey CSV to predict (law alone, law + kriging)")->check(CLI::ExistingFile);
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_option("--reference-distance", o->fit.law.reference_distance_m, "d0 [m]: P0 is the power at d0")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--min-distance", o->fit.law.min_distance_m, "Distances below are clamped [m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--bin-width", o->fit.semivariogram.bin_width_m, "Semivariogram lag bin [m]")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--max-lag", o->fit.semivariogram.max_lag_m, "Largest semivariogram lag [m] (0: half the survey's diagonal)")
      ->capture_default_str();
  sub->add_option("--confidence", o->fit.confidence, "Interval confidence")->check(CLI::Range(0.5, 0.999))->capture_default_str();
  sub->add_option("--bootstrap", o->fit.bootstrap_resamples, "Bootstrap-t replicates")
      ->check(CLI::Range(50, 100000))->capture_default_str();
  sub->add_option("--block", o->fit.block_m, "Path-block bootstrap block length [m] (0: 10 d_c)")->capture_default_str();
  sub->add_option("--min-readings", o->min_readings, "Fewest readings a node may have")
      ->check(CLI::Range(std::size_t{10}, std::size_t{1000000}))->capture_default_str();
  sub->add_option("--neighbours", o->neighbours, "Kriging neighbours (--test)")->check(CLI::Range(1, 1024))->capture_default_str();
  sub->add_flag("--global-kriging", o->global, "--test: also the global kriging predictor (O(sites^3); what local kriging costs)");
  sub->add_option("--seed", o->fit.seed, "Seed of the bootstrap draws")->capture_default_str();
  sub->add_option("--threads", o->fit.threads, "Bootstrap threads (results identical for any value)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  sub->add_flag("--no-figures", [o](std::int64_t) { o->figures = false; }, "Skip the figures (no gnuplot needed)");
  sub->add_flag("--no-maximum", [o](std::int64_t) { o->maximum = false; }, "Skip the where-is-the-maximum analysis");
  sub->add_flag("--json", o->json, "Print the JSON report instead of the tables");
  sub->callback([o, &exit_code] { exit_code = run_calibrate(*o); });
}

}  // namespace rftaxis::cli
