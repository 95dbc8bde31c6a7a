// The law with an elevation pattern (calibrate/maximum.hpp) against surveys drawn from the radio
// model itself (radio/antenna.hpp: a node above the robot's plane with a cos^q antenna), and the
// radio block that carries it back into a scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "rftaxis/calibrate/calibration.hpp"
#include "rftaxis/calibrate/maximum.hpp"
#include "rftaxis/calibrate/radio_block.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/radio/channel.hpp"
#include "synthetic_survey.hpp"

namespace rftaxis::calibrate {
namespace {

struct PatternWorld {
  double exponent = 2.2, noise_sd_db = 3.0;
  std::vector<radio::Node> nodes;
};

PatternWorld three_anchors() {
  PatternWorld w;
  auto node = [](const char* name, Vec3 p, double height, double q) {
    radio::Node n{name, p, -5.0};
    n.height_m = height, n.antenna.exponent = q;
    return n;
  };
  w.nodes = {node("a", Vec3(1.0, 1.0, 0), 1.0, 2.0), node("b", Vec3(8.0, 2.0, 0), 0.6, 4.0),
             node("c", Vec3(4.0, 6.5, 0), 1.2, 0.0)};
  return w;
}

/// A survey along a robot path in the plane z = 0 of the 2-D channel: the mean field plus i.i.d.
/// Gaussian noise per reading; the survey's nodes at their antenna positions (x, y, height).
Survey draw(const PatternWorld& w, Rng& rng) {
  radio::ChannelSpec spec;
  spec.path_loss =
      radio::LogDistancePathLoss{w.exponent, 1.0, 40.0, radio::LogDistancePathLoss::NearField::kContinued, 0.1};
  spec.nodes = w.nodes;
  const auto ch = radio::Channel::realize(spec, 1);
  testing::PathSpec ps;
  ps.length_m = 150, ps.step_m = 0.1, ps.height_m = 0.0;
  const auto stops = testing::robot_path(ps, rng);
  std::vector<RawReading> rows;
  std::vector<std::string> names;
  std::vector<Vec3> positions;
  for (const auto& n : w.nodes) names.push_back(n.name), positions.push_back(n.antenna_position());
  for (std::size_t s = 0; s < stops.size(); ++s)
    for (std::size_t i = 0; i < w.nodes.size(); ++i)
      rows.push_back({stops[s], static_cast<std::uint32_t>(i), ch.mean_dbm(i, stops[s]) + w.noise_sd_db * rng.normal(),
                      0.3 * static_cast<double>(s), 0});
  return make_survey(rows, true, names, positions, "<pattern world>");
}

// With i.i.d. noise the model is linear in (P0, n, q) and OLS is unbiased: over R surveys the mean
// estimate lies within 4 standard errors of the mean (sd / sqrt R) of the truth. The isotropic node
// is held at its bound q >= 0.
TEST(PatternLaw, RecoversTheExponentAndEachNodesPatternFromSurveysOfTheRadioModel) {
  const PatternWorld w = three_anchors();
  const int R = 12;
  std::vector<std::vector<double>> q(w.nodes.size());
  std::vector<double> n;
  Rng rng(2024);
  for (int r = 0; r < R; ++r) {
    const PatternLaw law = fit_pattern_law(draw(w, rng), LawOptions{});
    n.push_back(law.exponent);
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      q[i].push_back(law.q[i]);
      EXPECT_GE(law.q[i], 0.0);
      EXPECT_NEAR(law.height_m[i], w.nodes[i].height_m, 1e-12);
      EXPECT_NEAR(law.p0_dbm[i], -45.0, 3.0);  // tx - L0; +-3 dB is > 10 s.e. at 1500 readings
    }
    EXPECT_NEAR(law.residual_sd_db, w.noise_sd_db, 0.2);  // sd of s^2: sigma sqrt(2/N) ~ 0.06 dB
  }
  auto mean_sd = [](const std::vector<double>& v) {
    double m = 0, ss = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    for (double x : v) ss += (x - m) * (x - m);
    return std::pair{m, std::sqrt(ss / static_cast<double>(v.size() - 1))};
  };
  const auto [nm, ns] = mean_sd(n);
  EXPECT_NEAR(nm, w.exponent, 4.0 * ns / std::sqrt(R));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto [qm, qs] = mean_sd(q[i]);
    EXPECT_NEAR(qm, w.nodes[i].antenna.exponent, 4.0 * qs / std::sqrt(R)) << w.nodes[i].name;
    EXPECT_LT(qs, 0.25 * w.nodes[i].antenna.exponent) << "the survey resolves q";
  }
}

TEST(PatternLaw, TheRadioBlockCarriesHeightsAndPatternsIntoAScenario) {
  Rng rng(7);
  const PatternWorld w = three_anchors();
  const Survey s = draw(w, rng);
  CalibrationOptions o;
  o.bootstrap_resamples = 50, o.block_resamples = 50;
  const Calibration c = calibrate(s, o);
  const PatternLaw law = fit_pattern_law(s, o.law);
  RadioBlockOptions rb;
  rb.mean_height_m = 0.9;
  rb.pattern = &law;
  const auto yaml = radio_block_yaml(c, rb);
  const auto scenario =
      experiment::parse_scenario("world: {bounds: {min: [0, 0], max: [9, 7]}}\n" + yaml, "<radio block>");
  const auto& pl = std::get<radio::LogDistancePathLoss>(scenario.channel.path_loss);
  EXPECT_NEAR(pl.exponent, law.exponent, 1e-4);
  EXPECT_NEAR(pl.min_distance_m, o.law.min_distance_m, 1e-12);
  ASSERT_EQ(scenario.channel.nodes.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& n = scenario.channel.nodes[i];
    EXPECT_NEAR(n.height_m, law.height_m[i], 1e-3);
    EXPECT_NEAR(n.antenna.exponent, law.q[i], 1e-3);
    EXPECT_NEAR(n.tx_power_dbm - pl.reference_loss_db, law.p0_dbm[i], 2e-3);
    EXPECT_EQ(n.position.z(), 0.0);
  }
}

TEST(PatternLaw, ScenarioKeysAreCheckedAndNamed) {
  const std::string world2 = "world: {bounds: {min: [0, 0], max: [9, 7]}}\n";
  auto parse = [](const std::string& text) { return experiment::parse_scenario(text, "<s>"); };
  const auto ok =
      parse(world2 + "nodes:\n  - {name: a, position: [1, 1], height_m: 1.1, antenna: {elevation_exponent: 2}}\n");
  EXPECT_EQ(ok.channel.nodes[0].height_m, 1.1);
  EXPECT_EQ(ok.channel.nodes[0].antenna.exponent, 2.0);
  auto message = [&](const std::string& text) {
    try {
      parse(text);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(world2 + "nodes:\n  - {name: a, position: [1, 1], antenna: {elevation_exponent: -1}}\n")
                .find("nodes[0].antenna.elevation_exponent"),
            std::string::npos);
  EXPECT_NE(message(world2 + "nodes:\n  - {name: a, position: [1, 1], antenna: {elevation_exponent: 1, gain: 2}}\n")
                .find("gain"),
            std::string::npos);
  EXPECT_NE(message("world: {dimensions: 3, bounds: {min: [0, 0, 0], max: [9, 7, 3]}}\n"
                    "nodes:\n  - {name: a, position: [1, 1, 1], height_m: 1}\n")
                .find("nodes[0].height_m"),
            std::string::npos);
}

}  // namespace
}  // namespace rftaxis::calibrate
