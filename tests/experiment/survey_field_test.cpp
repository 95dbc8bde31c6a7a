// radio.survey: a measured survey as the field of a scenario's nodes (experiment/survey_field.hpp).
#include "rftaxis/experiment/survey_field.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rftaxis/calibrate/law_fit.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::experiment {
namespace {

const std::filesystem::path kRoot(RFTAXIS_SOURCE_DIR);

TEST(SurveyField, TheFlatLoadsSixMeasuredAnchors) {
  const Scenario s = load_scenario(kRoot / "bench/flat/anchor1.yaml");
  ASSERT_EQ(s.survey_nodes.size(), 6u);
  ASSERT_EQ(s.channel.measured.size(), 6u);
  const auto channel = episode_channel(s, s.seed, 0);
  for (std::size_t i = 0; i < 6; ++i) {
    const radio::MeasuredField* f = channel.measured(i);
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(s.survey_nodes[i].name, "anchor" + std::to_string(i + 1));
    EXPECT_GT(s.survey_nodes[i].readings, 3000u);
    // mean_dbm is the law plus the gridded residual; the synthetic model is not used.
    const Vec3 x(4.2, 3.6, 0.0);
    EXPECT_DOUBLE_EQ(channel.mean_dbm(i, x), f->law_dbm(x) + f->residual_db(x));
    EXPECT_NEAR(f->law().survey_height_m, 1.3, 1e-12);
  }
}

// Issue 26: anchor1's residuals give a degenerate semivariogram (the range at its upper bound, 10 x
// the largest lag: no decorrelation within the lags), which was kriged without a word. The load
// notes it, naming the node and the range used; the five others fit and say nothing.
TEST(SurveyField, ADegenerateSemivariogramIsNotedNamingTheNode) {
  const Scenario s = load_scenario(kRoot / "bench/flat/anchor1.yaml");
  std::vector<std::string> degenerate;
  for (const auto& note : s.notes)
    if (note.find("semivariogram is degenerate") != std::string::npos) degenerate.push_back(note);
  ASSERT_EQ(degenerate.size(), 1u) << ::testing::PrintToString(s.notes);
  EXPECT_EQ(degenerate[0].rfind("radio.survey: node 'anchor1': ", 0), 0u) << degenerate[0];
  EXPECT_NE(degenerate[0].find("range at its bound"), std::string::npos) << degenerate[0];
  EXPECT_NE(degenerate[0].find(round_trip(s.survey_nodes.at(0).correlation_m) + " m"), std::string::npos) << degenerate[0];
  for (const auto& note : s.notes) EXPECT_EQ(note.find("kriging failed"), std::string::npos) << note;
}

// The grid (bilinear, 0.1 m) against kriging at the point, over the surveyed part of the flat.
// Claim (docs/calibrate.md): RMS difference below 0.1 x the nugget, and the largest below the
// nugget: the grid's error is small against what a single reading scatters.
TEST(SurveyField, TheGridCostsLittleAgainstKrigingAtThePoint) {
  const Scenario s = load_scenario(kRoot / "bench/flat/anchor1.yaml");
  Rng rng(4);
  for (const auto& node : s.survey_nodes) {
    double se = 0, worst = 0;
    int n = 0;
    for (int k = 0; k < 400; ++k) {
      const Vec3 x(rng.uniform(0.5, 6.0), rng.uniform(0.5, 6.8), 0.0);  // living room, hall, bedroom
      const double d = node.field->residual_db(x) - node.field->residual_exact(x).mean_db;
      se += d * d, worst = std::max(worst, std::abs(d)), ++n;
    }
    const double rms = std::sqrt(se / n);
    std::printf("%s: grid vs point kriging rms %.3f dB, max %.3f dB (nugget %.2f dB)\n", node.name.c_str(), rms, worst, node.nugget_db);
    EXPECT_LT(rms, 0.1 * node.nugget_db) << node.name;
    EXPECT_LT(worst, node.nugget_db) << node.name;
  }
}

struct Scratch {
  // One directory per process: ctest runs each test in its own process, several at once.
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rftaxis_survey_field_test_" + std::to_string(::getpid()));
  Scratch() { std::filesystem::create_directories(dir); }
  ~Scratch() { std::filesystem::remove_all(dir); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

// A straight survey of one node: readings every 0.1 m along y = 1 from x = 0 to 9 following a known law.
std::string line_survey(double p0, double n) {
  std::string csv = "x_m,y_m,z_m,node,rssi_dbm,time_s\n";
  for (int i = 0; i <= 90; ++i) {
    const double x = 0.1 * i, d = std::hypot(x - 5.0, 1.0 - 4.0, 1.0);
    const double wiggle = 2.0 * std::sin(1.7 * x);  // a smooth residual for the kriging to carry
    csv += std::to_string(x) + ",1,1,a," + std::to_string(p0 - 10 * n * std::log10(d) + wiggle) + "," + std::to_string(i) + "\n";
    csv += std::to_string(x) + ",1.3,1,a," + std::to_string(p0 - 10 * n * std::log10(std::hypot(x - 5.0, -2.7, 1.0)) + wiggle) + "," +
           std::to_string(i + 0.5) + "\n";
  }
  return csv;
}

std::string scenario(const std::string& extra_node = "", const std::string& position = "[5, 4]") {
  return "world: {bounds: {min: [0, 0], max: [10, 8]}}\n"
         "radio:\n  survey: {file: s.csv, nodes: n.csv, grid_m: 0.1}\n"
         "nodes:\n  - {name: a, position: " + position + "}\n" + extra_node +
         "robot: {start: [1, 7]}\n";
}

TEST(SurveyField, FollowsTheSurveyAndFallsBackToTheLawFarAway) {
  Scratch t;
  t.write("s.csv", line_survey(-40.0, 2.0));
  t.write("n.csv", "node,x_m,y_m,z_m\na,5,4,2\n");
  const auto file = t.write("sc.yaml", scenario("  - {name: b, position: [2, 2]}\n"));
  const Scenario s = load_scenario(file);
  ASSERT_EQ(s.survey_nodes.size(), 1u);  // b is not in the survey: synthetic
  EXPECT_EQ(s.channel.measured[1], nullptr);
  // ...and the load says so (issue 26: it stayed synthetic silently); the commands print it.
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_EQ(s.notes[0].rfind("radio.survey: node 'b' is not in ", 0), 0u) << s.notes[0];
  EXPECT_NE(s.notes[0].find("s.csv: its field is the synthetic model"), std::string::npos) << s.notes[0];
  const auto& a = s.survey_nodes[0];
  const radio::MeasuredField& f = *a.field;
  // On the line the field is the survey (the law + the wiggle the law cannot fit); far from it the
  // kriged residual decays to 0 and the field is the fitted law.
  double worst = 0;
  for (double x = 1.0; x <= 8.0; x += 0.35) {
    const Vec3 p(x, 1.0, 0.0);
    const double truth = -40.0 - 20.0 * std::log10(std::hypot(x - 5.0, -3.0, 1.0)) + 2.0 * std::sin(1.7 * x);
    worst = std::max(worst, std::abs(f.mean_dbm(p) - truth));
  }
  EXPECT_LT(worst, 1.0) << "sigma " << a.sigma_db << " d_c " << a.correlation_m << " nugget " << a.nugget_db;
  const Vec3 far(5.0, 7.9, 0.0);  // 6.6 m from the line
  EXPECT_LT(std::abs(f.residual_db(far)), 0.05 * a.sigma_db + 1e-9);
  EXPECT_NEAR(f.posterior_sd_db(far), a.sigma_db, 0.05 * a.sigma_db);
  EXPECT_LT(f.posterior_sd_db(Vec3(3.0, 1.15, 0)), 0.5 * a.sigma_db);
}

std::string load_error(const Scratch& t, const std::string& yaml) {
  try {
    load_scenario(t.write("sc.yaml", yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SurveyField, BadInputIsAConfigErrorNamingTheKeyOrTheRow) {
  Scratch t;
  const std::string sc = (t.dir / "sc.yaml").string(), sv = (t.dir / "s.csv").string(), nc = (t.dir / "n.csv").string();
  t.write("n.csv", "node,x_m,y_m,z_m\na,5,4,2\n");
  EXPECT_EQ(load_error(t, scenario()), sc + ":3: radio.survey.file: no such file: " + sv);
  t.write("s.csv", line_survey(-40.0, 2.0));
  EXPECT_EQ(load_error(t, scenario("", "[5.5, 4]")),
            sc + ": nodes[0].position: node 'a' is at (5.500000, 4.000000), the survey's node file puts it at (5.000000, "
                 "4.000000) (" + nc + ":2)");
  t.write("s.csv", "x_m,y_m,node,rssi_dbm\n1,1,a,-50\n11,1,a,-50\n");
  EXPECT_EQ(load_error(t, scenario()), sv + ":3: x_m: reading outside world.bounds of " + sc);
  t.write("s.csv", "x_m,y_m,node,rssi_dbm\n1,1,c,-50\n");
  EXPECT_EQ(load_error(t, scenario()), sc + ":3: radio.survey.file: the survey has none of the scenario's nodes");
  t.write("s.csv", "x_m,y_m,node,rssi_dbm\n1,1,a,-50\n2,1,a,-51\n");
  EXPECT_EQ(load_error(t, scenario()), sv + ":2: node: node 'a' has 2 readings, fewer than the minimum 30");
  t.write("s.csv", line_survey(-40.0, 2.0));
  EXPECT_EQ(load_error(t, "world: {bounds: {min: [0, 0], max: [10, 8]}}\nradio:\n  survey: {file: s.csv, nodes: n.csv, grid_m: 0}\n"
                          "nodes:\n  - {name: a, position: [5, 4]}\n"),
            sc + ":3: radio.survey.grid_m: must be in [0.01, 5] m, got 0");
}

}  // namespace
}  // namespace rftaxis::experiment
