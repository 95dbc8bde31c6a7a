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
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/calibration_run.hpp"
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
  experiment::CalibrationRequest request;
  request.survey = o.survey;
  for (const auto& a : o.node_args) request.nodes.push_back(parse_node_arg(a));
  request.nodes_file = o.nodes_file;
  if (!o.scenario.file.empty()) request.scenario = o.scenario.load();
  request.test = o.test;
  request.fit = o.fit;
  request.min_readings = o.min_readings;
  request.neighbours = o.neighbours;
  request.global_kriging = o.global;
  request.maximum = o.maximum;
  const experiment::CalibrationRun run = experiment::run_calibration(request);
  const calibrate::Calibration& c = run.calibration;
  const calibrate::Survey& survey = run.survey;
  const auto& held = run.held_out;
  const auto& maxima = run.maxima;
  const nlohmann::json& j = run.report;
  const std::optional<experiment::Scenario>& scenario = request.scenario;
  std::cerr << "calibrate: " << survey.readings() << " readings of " << survey.nodes.size() << " nodes at "
            << survey.stops << " stops (" << run.skipped_empty_rssi << " empty rssi_dbm cells skipped)\n";

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  {
    std::ofstream y(dir / "radio.yaml");
    y << run.radio_yaml;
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
      std::cout
          << "\n## Where is the maximum? (strongest 1 % of the readings; law with an elevation pattern cos^q)\n\n";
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
