// Scenario files: every shipped example loads; bad input is rejected with file, line, key, reason.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::experiment {
namespace {

const char* kMinimal = R"(seed: 3
world:
  dimensions: 2
  bounds: {min: [0, 0], max: [10, 10]}
radio:
  path_loss: {model: log_distance, exponent: 2.5}
  fading: {model: none}
  noise_sigma_db: 0
  quantization_db: 0
nodes:
  - {name: n1, position: [5, 5], tx_power_dbm: 10}
)";

ConfigError expect_error(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  try {
    parse_scenario(yaml, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", 0, "", "");
}

TEST(Scenario, MinimalIsThePapersAbstractModel) {
  const Scenario s = parse_scenario(kMinimal, "test.yaml");
  EXPECT_EQ(s.seed, 3u);
  EXPECT_FALSE(s.channel.shadowing.has_value());
  EXPECT_EQ(s.channel.fading.model, radio::FadingSpec::Model::kNone);
  EXPECT_EQ(s.measurement.quantization_db, 0.0);
  EXPECT_EQ(s.measurement.noise_sigma_db, 0.0);
  EXPECT_EQ(s.objective.nodes.at(0), "n1");
  // Default L0 = Friis at d0 = 1 m, 2.4 GHz: 40.052008 dB (the ns-3 reference table's row).
  EXPECT_NEAR(std::get<radio::LogDistancePathLoss>(s.channel.path_loss).reference_loss_db, 40.052008, 1e-6);
}

TEST(Scenario, UnknownKeyNamesFileLineAndKey) {
  std::string yaml = kMinimal;
  yaml += "robot: {platform: ground, sped_mps: 1}\n";
  const auto e = expect_error(yaml);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "robot.sped_mps");
  EXPECT_EQ(e.reason(), "unknown key");
}

TEST(Scenario, WrongTypeIsRejected) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("exponent: 2.5"), 13, "exponent: abc");
  const auto e = expect_error(yaml);
  EXPECT_EQ(e.key(), "radio.path_loss.exponent");
  EXPECT_EQ(e.line(), 6);
  EXPECT_NE(e.reason().find("expected a number"), std::string::npos);
}

TEST(Scenario, ImpossibleValuesAreRejected) {
  struct Case {
    std::string path, value, key;
  };
  for (const Case& c : std::vector<Case>{{"radio.path_loss.exponent", "-1", "radio.path_loss.exponent"},
                                         {"radio.frequency_hz", "0", "radio.frequency_hz"},
                                         {"nodes.0.position", "[50, 5]", "nodes[0].position"},
                                         {"radio.packet_loss", "1.5", "radio.packet_loss"},
                                         {"world.dimensions", "4", "world.dimensions"},
                                         {"taxis.algorithm", "gradient_magic", "taxis.algorithm"},
                                         {"objective.seek", "nobody", "objective.seek"},
                                         {"robot.start", "[1, 2, 3]", "robot.start"},
                                         {"robot.heading_noise_rad", "-0.01", "robot.heading_noise_rad"},
                                         {"robot.heading_noise_rad", "0.5", "robot.heading_noise_rad"},
                                         {"taxis.continuous.fit_peak", "maybe", "taxis.continuous.fit_peak"},
                                         {"taxis.continuous.weave_period_m", "0", "taxis.continuous.weave_period_m"}}) {
    const auto e = expect_error(kMinimal, {{c.path, c.value}});
    EXPECT_EQ(e.key(), c.key) << c.path << "=" << c.value << ": " << e.what();
    EXPECT_NE(e.file().find("--set " + c.path), std::string::npos) << e.what();
  }
}

TEST(Scenario, SetOverridesAnyKey) {
  const Scenario s = parse_scenario(kMinimal, "test.yaml",
                                    {parse_override("radio.noise_sigma_db=3.5"), parse_override("taxis.algorithm=spsa"),
                                     parse_override("radio.shadowing={sigma_db: 4, correlation_m: 2}")});
  EXPECT_EQ(s.measurement.noise_sigma_db, 3.5);
  EXPECT_EQ(s.taxis.algorithm, TaxisSpec::Algorithm::kSpsa);
  ASSERT_TRUE(s.channel.shadowing.has_value());
  EXPECT_EQ(s.channel.shadowing->sigma_db, 4.0);
  EXPECT_THROW(parse_override("no_equals_sign"), ConfigError);
}

TEST(Scenario, SettingsTheAlgorithmDoesNotUseAreNoted) {
  std::string yaml = kMinimal;
  yaml += "taxis: {algorithm: chemotaxis, estimator: linear_fit, gains: {a: 1}}\n";
  const Scenario s = parse_scenario(yaml, "test.yaml");
  EXPECT_EQ(s.taxis.ignored, (std::vector<std::string>{"taxis.estimator", "taxis.gains"}));
}

// Issue 26: the default start (2, 2) clamped onto the bound of a world 1 m wide overlapped the
// bounds, so every command refused the scenario, `rftaxis field` too, which drives no robot.
TEST(Scenario, TheDefaultStartFitsANarrowWorld) {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("max: [10, 10]"), 13, "max: [10, 1]");
  yaml.replace(yaml.find("position: [5, 5]"), 16, "position: [5, 0.5]");
  const Scenario s = parse_scenario(yaml, "narrow.yaml");
  EXPECT_EQ(s.robot.start.x(), 2.0);
  EXPECT_GE(s.robot.start.y() - s.robot.radius_m, 0.0);
  EXPECT_LE(s.robot.start.y() + s.robot.radius_m, 1.0);
  EXPECT_TRUE(make_floor_plan(s).free(s.robot.start));
  // A default start that was free stays where it was; a start given on the bound is still refused.
  EXPECT_EQ(parse_scenario(kMinimal, "test.yaml").robot.start, Vec3(2, 2, 0));
  const ConfigError e = expect_error(yaml, {{"robot.start", "[2, 1]"}});
  EXPECT_EQ(e.key(), "robot.start");
  EXPECT_NE(std::string(e.what()).find("at its start overlaps"), std::string::npos) << e.what();
}

TEST(Scenario, DefaultAndShippedExamplesLoad) {
  EXPECT_NO_THROW(default_scenario());
  const std::filesystem::path dir = std::filesystem::path(RFTAXIS_SOURCE_DIR) / "examples";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(entry.path())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 3);
}

TEST(Scenario, MissingFileIsAConfigError) {
  EXPECT_THROW(load_scenario("/nonexistent/scenario.yaml"), ConfigError);
}

// Issue 12, bad input: errors found after parsing still name the file and line. A node sealed in
// by blocking walls: make_floor says "no free path" at the node's line; a --set position names the
// override instead of a line. A world.map that cannot be opened is the scenario's world.map line.
TEST(Scenario, NoFreePathNamesTheNodesLine) {
  const std::string yaml = std::string(kMinimal).replace(
      std::string(kMinimal).find("radio:"), 0,
      "  walls:\n"
      "    - {from: [6, 6], to: [9, 6], loss_db: 3}\n"
      "    - {from: [9, 6], to: [9, 9], loss_db: 3}\n"
      "    - {from: [9, 9], to: [6, 9], loss_db: 3}\n"
      "    - {from: [6, 9], to: [6, 6], loss_db: 3}\n");
  const Scenario s = parse_scenario(yaml, "sealed.yaml", {{"nodes.0.position", "[7.5, 7.5]"}, {"robot.start", "[2, 2]"}});
  try {
    make_floor(s);
    ADD_FAILURE() << "no ConfigError for a sealed node";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "sealed.yaml (--set nodes.0.position=[7.5, 7.5])");
    EXPECT_EQ(e.key(), "nodes[0].position");
    EXPECT_NE(e.reason().find("no free path"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("(7.5, 7.5)"), std::string::npos) << e.reason();
  }
  std::string in_file = yaml;
  in_file.replace(in_file.find("position: [5, 5]"), 16, "position: [7.5, 7.5]");
  const Scenario f = parse_scenario(in_file, "sealed.yaml", {{"robot.start", "[2, 2]"}});
  try {
    make_floor(f);
    ADD_FAILURE() << "no ConfigError for a sealed node";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "sealed.yaml");
    EXPECT_EQ(e.line(), 16);  // the node's line, after the four walls
    EXPECT_EQ(e.key(), "nodes[0].position");
  }
}

TEST(Scenario, AMissingMapFileIsTheScenariosWorldMapLine) {
  const std::string yaml = std::string(kMinimal).replace(std::string(kMinimal).find("radio:"), 0,
                                                         "  map: /nonexistent/rftaxis/map.yaml\n");
  const auto e = expect_error(yaml);
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "world.map");
  EXPECT_NE(e.reason().find("cannot open map file"), std::string::npos) << e.reason();
}

// Issue 26, the map against the world. A 10 m x 10 m map_server map at 0.5 m (origin (0, 0)), free
// but for a thick occupied block [6, 8] x [6, 8] and an unknown one [0, 2] x [8, 10], both 4 cells
// across, so a robot of radius 0.2 m at their centres touches no edge of the outline. pad_x_m more
// metres of unknown cells extend it to the right (a padded map).
std::filesystem::path write_map(const std::string& name, double pad_x_m = 0.0) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("rftaxis_scenario_map_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  constexpr double kRes = 0.5;
  const int w = static_cast<int>(std::lround((10.0 + pad_x_m) / kRes)), h = 20;
  std::ofstream pgm(dir / (name + ".pgm"), std::ios::binary);
  pgm << "P5\n" << w << " " << h << "\n255\n";
  for (int row = h - 1; row >= 0; --row)  // the image's top row is the map's last
    for (int x = 0; x < w; ++x) {
      const double cx = (x + 0.5) * kRes, cy = (row + 0.5) * kRes;
      const bool occupied = cx > 6 && cx < 8 && cy > 6 && cy < 8;
      const bool unknown = (cx < 2 && cy > 8) || cx > 10;
      pgm.put(static_cast<char>(occupied ? 0 : unknown ? 128 : 254));
    }
  const std::filesystem::path yaml = dir / (name + ".yaml");
  std::ofstream(yaml) << "image: " << name << ".pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                      << "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  return yaml;
}

std::string with_map(const std::filesystem::path& map, const std::string& bounds = "min: [0, 0], max: [10, 10]") {
  std::string yaml = kMinimal;
  yaml.replace(yaml.find("min: [0, 0], max: [10, 10]"), 26, bounds);
  return yaml.replace(yaml.find("radio:"), 0, "  map: " + map.string() + "\n");
}

TEST(Scenario, AMapWhoseFreeCellsLieOutsideTheBoundsIsRefused) {
  const std::filesystem::path map = write_map("plain");
  EXPECT_NO_THROW(parse_scenario(with_map(map), "test.yaml"));
  // The bounds 2 m short of the map's free floor on the right: refused at the map's line.
  const ConfigError e = expect_error(with_map(map, "min: [0, 0], max: [8, 10]"));
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.key(), "world.map");
  EXPECT_NE(e.reason().find("outside world.bounds"), std::string::npos) << e.reason();
  // A map padded beyond the bounds with unknown cells loads: nothing there is floor.
  EXPECT_NO_THROW(parse_scenario(with_map(write_map("padded", 4.0)), "test.yaml"));
}

TEST(Scenario, TheStartIsCheckedAgainstTheMapsCells) {
  const std::string yaml = with_map(write_map("plain"));
  EXPECT_NO_THROW(parse_scenario(yaml, "test.yaml", {{"robot.start", "[4, 4]"}}));
  // Centres of the occupied and the unknown block, 1 m from any edge of the outline.
  for (const auto& [start, what] : {std::pair{"[7, 7]", "occupied cell"}, std::pair{"[1, 9]", "unknown cell"}}) {
    const ConfigError e = expect_error(yaml, {{"robot.start", start}});
    EXPECT_EQ(e.key(), "robot.start") << start;
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.reason();
  }
  // Beyond the map (the bounds reach further than the map, the map's free cells inside them).
  const ConfigError e = expect_error(with_map(write_map("plain"), "min: [-3, 0], max: [10, 10]"), {{"robot.start", "[-1.5, 5]"}});
  EXPECT_EQ(e.key(), "robot.start");
  EXPECT_NE(e.reason().find("outside world.map"), std::string::npos) << e.reason();
}

TEST(Scenario, ANodeOutsideTheMapIsRefused) {
  const std::string yaml = with_map(write_map("plain"), "min: [-3, 0], max: [10, 10]");
  EXPECT_NO_THROW(parse_scenario(yaml, "test.yaml", {{"robot.start", "[4, 4]"}}));
  const ConfigError e = expect_error(yaml, {{"robot.start", "[4, 4]"}, {"nodes.0.position", "[-1.5, 5]"}});
  EXPECT_EQ(e.key(), "nodes[0].position");
  EXPECT_NE(e.reason().find("outside world.map"), std::string::npos) << e.reason();
  const ConfigError occupied = expect_error(yaml, {{"robot.start", "[4, 4]"}, {"nodes.0.position", "[7, 7]"}});
  EXPECT_NE(occupied.reason().find("occupied cell"), std::string::npos) << occupied.reason();
}

}  // namespace
}  // namespace rftaxis::experiment
