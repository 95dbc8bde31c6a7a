// The sweep's library side: spec parsing, the journal's durability rules, the episode codec and
// the intervals of its summaries.
#include "rftaxis/experiment/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/confidence.hpp"

namespace rftaxis::experiment {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rftaxis_sweep_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST(SweepSpec, PointsAreTheProductFirstAxisSlowest) {
  const SweepSpec s = parse_sweep_spec(R"(
runs: 3
seed: 5
axes:
  - {key: taxis.algorithm, values: [fdsa, spsa]}
  - {key: radio.noise_sigma_db, range: {from: 0, to: 0.3, step: 0.1}}
)",
                                       "<test>");
  ASSERT_EQ(s.point_count(), 8u);
  EXPECT_EQ(s.episode_count(), 24u);
  EXPECT_EQ(s.seed, 5u);
  const auto o = s.point_overrides(5);  // spsa, 0.1
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].value, "spsa");
  EXPECT_EQ(o[1].value, "0.1");
  EXPECT_EQ(s.point_overrides(7)[1].value, "0.3");  // the range includes its end, printed without 0.30000000000000004
  EXPECT_FALSE(s.axes[0].numeric);
  EXPECT_TRUE(s.axes[1].numeric);
  EXPECT_DOUBLE_EQ(s.point_scenario(7).measurement.noise_sigma_db, 0.3);
}

TEST(SweepSpec, ZippedKeysAdvanceTogetherAndIdentityFollowsTheSpec) {
  const std::string text = R"(
runs: 2
axes:
  - zip: [{key: taxis.gains.a, values: [1, 2, 3]}, {key: taxis.gains.h, values: [0.5, 0.6, 0.7]}]
)";
  const SweepSpec s = parse_sweep_spec(text, "<test>");
  ASSERT_EQ(s.point_count(), 3u);
  EXPECT_EQ(s.point_overrides(2)[1].value, "0.7");
  EXPECT_EQ(s.columns(), (std::vector<std::string>{"taxis.gains.a", "taxis.gains.h"}));
  const SweepSpec more = parse_sweep_spec(text + "seed: 9\n", "<test>");
  EXPECT_NE(s.identity(), more.identity());
  EXPECT_EQ(s.identity(), parse_sweep_spec(text, "<other name>").identity());
}

TEST(SweepSpec, BadSpecsNameTheKey) {
  const auto key_of = [](const std::string& yaml) {
    try {
      (void)parse_sweep_spec(yaml, "<test>");
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(key_of("runs: 0\naxes: []\n"), "runs");
  EXPECT_EQ(key_of("runs: 2\nrunz: 3\n"), "runz");
  EXPECT_EQ(key_of("runs: 2\naxes: [{key: taxis.algorithm, values: []}]\n"), "axes[0].values");
  EXPECT_EQ(key_of("runs: 2\naxes: [{key: taxis.algorithm, values: [a]}, {key: taxis.algorithm, values: [b]}]\n"),
            "axes[1].key");
  EXPECT_EQ(key_of("runs: 2\naxes: [{key: taxis.algorithm, values: [warp]}]\n"), "taxis.algorithm");
  EXPECT_EQ(key_of("runs: 2\naxes: [{key: taxis.nonsense, values: [1]}]\n"), "taxis.nonsense");
}

// Issue 26: an axis that every point's algorithm ignores (taxis.continuous.* under fdsa) gives
// identical points and a flat curve: refused, naming the axis key and its line. A key ignored at
// some points only is noted, as simulate notes it.
TEST(SweepSpec, AnAxisEveryPointIgnoresIsRefusedOneSomeIgnoreIsNoted) {
  try {
    (void)parse_sweep_spec("runs: 2\naxes:\n  - {key: taxis.continuous.window_m, values: [2, 4]}\n", "<test>");
    ADD_FAILURE() << "an axis that every point ignores was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "<test>");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "axes[0].key");
    EXPECT_NE(e.reason().find("taxis.continuous.window_m is ignored by every point (taxis.algorithm=fdsa)"),
              std::string::npos)
        << e.what();
  }
  // The second key of a zip, every point fdsa or spsa.
  EXPECT_THROW((void)parse_sweep_spec("runs: 2\naxes:\n  - zip:\n    - {key: taxis.algorithm, values: [fdsa, spsa]}\n"
                                      "    - {key: taxis.chemotaxis.run_length_m, values: [0.5, 1]}\n",
                                      "<test>"),
               ConfigError);
  const SweepSpec mixed = parse_sweep_spec(
      "runs: 2\nset: {taxis.continuous.window_m: 3}\naxes:\n  - {key: taxis.algorithm, values: [fdsa, continuous]}\n",
      "<test>");
  // (The built-in scenario's estimator and gains are noted too, for its continuous point.)
  EXPECT_NE(std::find(mixed.notes.begin(), mixed.notes.end(),
                      "taxis.continuous is ignored by taxis.algorithm=fdsa (at 1 of 2 points)"),
            mixed.notes.end())
      << ::testing::PrintToString(mixed.notes);
  const SweepSpec used = parse_sweep_spec(
      "runs: 2\nset: {taxis.algorithm: continuous}\naxes:\n  - {key: taxis.continuous.window_m, values: [2, 4]}\n",
      "<test>");
  for (const auto& note : used.notes) EXPECT_EQ(note.find("taxis.continuous"), std::string::npos) << note;
  EXPECT_EQ(used.point_count(), 2U);
}

// Issue 26: points x runs bounded with the count, before any point is loaded (a spec of a million
// points loaded every one of them to check it, and the engine and journal allocated for them all).
// Each spec's first point is invalid too (taxis.algorithm: warp): the size is what is reported.
TEST(SweepSpec, ItsSizeIsBoundedBeforeAnyPointIsLoaded) {
  try {
    (void)parse_sweep_spec("runs: 1\naxes:\n  - {key: taxis.algorithm, values: [warp]}\n"
                           "  - {key: radio.noise_sigma_db, range: {from: 0, to: 999, step: 1}}\n"
                           "  - {key: radio.quantization_db, range: {from: 0, to: 999, step: 1}}\n",
                           "<test>");
    ADD_FAILURE() << "a sweep of 1e6 points was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "axes[2].key");
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(e.reason().find("1000000 points (1 x 1000 x 1000), more than the " + std::to_string(kMaxSweepPoints)),
              std::string::npos)
        << e.what();
  }
  try {
    (void)parse_sweep_spec("runs: 100000000\naxes:\n  - {key: taxis.algorithm, values: [warp, fdsa]}\n", "<test>");
    ADD_FAILURE() << "a sweep of 2e8 episodes was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "runs");
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(e.reason().find("2 points x 100000000 runs = 200000000 episodes, more than the " +
                              std::to_string(kMaxSweepEpisodes)),
              std::string::npos)
        << e.what();
  }
  // At the bound itself it is accepted (the built-in scenario's points are valid).
  const SweepSpec at = parse_sweep_spec("runs: " + std::to_string(kMaxSweepEpisodes / 2) +
                                            "\naxes:\n  - {key: taxis.algorithm, values: [fdsa, spsa]}\n",
                                        "<test>");
  EXPECT_EQ(at.episode_count(), kMaxSweepEpisodes);
}

// Issue 26: a survey-backed base scenario was read and kriged once per point (and again when the
// engine loaded the point): now once per distinct survey input. A straight survey of one node.
TEST(SweepSpec, ASurveyBackedScenarioIsReadOncePerSurvey) {
  const fs::path dir = fresh_dir("survey");
  fs::create_directories(dir);
  std::string csv = "x_m,y_m,z_m,node,rssi_dbm,time_s\n";
  for (int i = 0; i <= 90; ++i)
    for (const double y : {1.0, 1.3}) {
      const double x = 0.1 * i, d = std::hypot(x - 5.0, y - 4.0, 1.0);
      csv += std::to_string(x) + "," + std::to_string(y) + ",1,a," +
             std::to_string(-40.0 - 20.0 * std::log10(d) + 2.0 * std::sin(1.7 * x)) + "," +
             std::to_string(i + (y - 1.0)) + "\n";
    }
  std::ofstream(dir / "s.csv") << csv;
  std::ofstream(dir / "n.csv") << "node,x_m,y_m,z_m\na,5,4,2\n";
  std::ofstream(dir / "base.yaml") << "world: {bounds: {min: [0, 0], max: [10, 8]}}\n"
                                      "radio:\n  survey: {file: s.csv, nodes: n.csv, grid_m: 0.2}\n"
                                      "nodes:\n  - {name: a, position: [5, 4]}\nrobot: {start: [1, 7]}\n";
  const SweepSpec s = parse_sweep_spec(
      "scenario: base.yaml\nruns: 1\naxes:\n  - {key: robot.speed_mps, values: [0.3, 0.4, 0.5]}\n"
      "  - {key: radio.survey.grid_m, values: [0.2, 0.25]}\n",
      (dir / "spec.yaml").string());
  ASSERT_EQ(s.point_count(), 6u);
  // Points 0, 2, 4 share grid_m 0.2 (and the base scenario's load); 1, 3, 5 grid_m 0.25.
  EXPECT_EQ(s.survey_cache->builds(), 2u);
  const Scenario p0 = s.point_scenario(0), p1 = s.point_scenario(1), p4 = s.point_scenario(4);
  ASSERT_NE(p0.channel.measured.at(0), nullptr);
  EXPECT_EQ(p0.channel.measured[0].get(), p4.channel.measured.at(0).get());
  EXPECT_EQ(p0.survey_nodes.at(0).field.get(), p0.channel.measured[0].get());
  EXPECT_NE(p0.channel.measured[0].get(), p1.channel.measured.at(0).get());
  EXPECT_EQ(p1.channel.measured[0]->grid().cell_m, 0.25);
  // The engine's copy of the spec shares the cache: running a unit builds nothing new.
  const SweepEngine engine(s);
  (void)engine.run_unit(5);
  EXPECT_EQ(s.survey_cache->builds(), 2u);
  fs::remove_all(dir);
}

TEST(EpisodeCodec, RoundTripsEveryFieldExactly) {
  EpisodeResult r;
  r.index = 17, r.seed = 0xfedcba9876543210ULL, r.success = true, r.final_error_m = 0.1 + 0.2;
  r.estimate_error_m = 1e-300, r.path_length_m = 123.456789012345678, r.straight_m = 3, r.geodesic_m = 4.5;
  r.contacts = 7, r.wall_crossings = 0, r.success_radius_m = 1,
  r.reach_path_m = std::numeric_limits<double>::infinity();
  r.packets = 12345, r.time_s = 99.5, r.iterations = 40, r.holds = 2, r.arrived = true, r.uncertainty_m = 0.25;
  r.rejected_peaks = 1, r.noise_sigma_db = std::nan(""), r.sweep_noise_sigma_db = 2.5, r.ascent_reaches = false;
  r.ascent_reach_path_m = 17.25, r.gain_fallback = true, r.termination = "budget exhausted (path)";
  const EpisodeResult b = decode_episode(encode_episode(r));
  EXPECT_TRUE(b.gain_fallback);
  EXPECT_EQ(encode_episode(b), encode_episode(r));
  EXPECT_EQ(b.final_error_m, r.final_error_m);
  EXPECT_TRUE(std::isinf(b.reach_path_m));
  EXPECT_TRUE(std::isnan(b.noise_sigma_db));
  EXPECT_EQ(b.termination, r.termination);
  EXPECT_THROW(decode_episode("1 2 3"), Error);
}

TEST(SweepJournal, KeepsWhatFinishedCutsATornTailRefusesAnotherSpec) {
  const fs::path dir = fresh_dir("journal");
  EpisodeResult r;
  r.termination = "converged";
  {
    SweepJournal j(dir, "aaaa", 5);
    for (std::uint64_t u : {3u, 0u, 4u}) {
      r.index = u;
      j.append(u, r);
    }
    j.append(3, r);  // twice: kept once
    EXPECT_EQ(j.done_count(), 3u);
  }
  const auto intact = fs::file_size(dir / "journal.txt");
  {
    std::ofstream(dir / "journal.txt", std::ios::app) << "0123456789abcdef 1 torn";  // no newline
  }
  {
    SweepJournal j(dir, "aaaa", 5);
    EXPECT_EQ(j.done_count(), 3u);
    EXPECT_TRUE(j.done(4));
    EXPECT_FALSE(j.done(1));
    EXPECT_GT(j.discarded_bytes(), 0u);
    EXPECT_EQ(fs::file_size(dir / "journal.txt"), intact);
    EXPECT_THROW(j.for_each([](std::uint64_t, const EpisodeResult&) {}), Error);  // units 1, 2 missing
    for (std::uint64_t u : {1u, 2u}) {
      r.index = u;
      j.append(u, r);
    }
    std::vector<std::uint64_t> order;
    j.for_each([&](std::uint64_t u, const EpisodeResult& e) {
      EXPECT_EQ(e.index, u);
      order.push_back(u);
    });
    EXPECT_EQ(order, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  }
  EXPECT_THROW(SweepJournal(dir, "bbbb", 5), ConfigError);
  EXPECT_THROW(SweepJournal(dir, "aaaa", 6), ConfigError);
  fs::remove_all(dir);
}

// Issue 26: a resumed sweep merged old and new episodes when a file the scenario reads changed.
// A base scenario with a map (YAML + PGM) and a survey (CSV + node CSV): each file's bytes are in
// the identity, and a journal of the old identity refuses the new one naming the changed file.
TEST(SweepSpec, TheFilesItsScenarioReadsAreInItsIdentity) {
  const fs::path dir = fresh_dir("inputs");
  fs::create_directories(dir);
  std::string csv = "x_m,y_m,z_m,node,rssi_dbm,time_s\n";
  for (int i = 0; i <= 90; ++i)
    for (const double y : {1.0, 1.3}) {
      const double x = 0.1 * i, d = std::hypot(x - 5.0, y - 4.0, 1.0);
      csv += std::to_string(x) + "," + std::to_string(y) + ",1,a," + std::to_string(-40.0 - 20.0 * std::log10(d)) +
             "," + std::to_string(i + (y - 1.0)) + "\n";
    }
  std::ofstream(dir / "s.csv") << csv;
  std::ofstream(dir / "n.csv") << "node,x_m,y_m,z_m\na,5,4,2\n";
  // A 10 m x 8 m map at 0.5 m, free but for an occupied cell at (8.25, 6.25).
  const auto write_pgm = [&](int occupied_x) {
    std::ofstream pgm(dir / "m.pgm", std::ios::binary);
    pgm << "P5\n20 16\n255\n";
    for (int row = 15; row >= 0; --row)
      for (int x = 0; x < 20; ++x) pgm.put(static_cast<char>(row == 12 && x == occupied_x ? 0 : 254));
  };
  write_pgm(16);
  std::ofstream(dir / "m.yaml") << "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n";
  std::ofstream(dir / "base.yaml") << "world: {bounds: {min: [0, 0], max: [10, 8]}, map: m.yaml}\n"
                                      "radio:\n  survey: {file: s.csv, nodes: n.csv, grid_m: 0.5}\n"
                                      "nodes:\n  - {name: a, position: [5, 4]}\nrobot: {start: [1, 7]}\n";
  const std::string text = "scenario: base.yaml\nruns: 2\naxes:\n  - {key: robot.speed_mps, values: [0.3, 0.4]}\n";
  const auto spec = [&] { return parse_sweep_spec(text, (dir / "spec.yaml").string()); };
  const SweepSpec before = spec();
  std::vector<std::string> files;
  for (const auto& in : before.inputs) files.push_back(in.file.filename().string());
  EXPECT_EQ(files, (std::vector<std::string>{"m.yaml", "m.pgm", "s.csv", "n.csv"}));
  EXPECT_EQ(spec().identity(), before.identity());
  const fs::path out = dir / "out";
  (void)SweepJournal(out, sha256_hex(before.identity()), before.episode_count(), before.identity_items());
  // Change each file in turn (and put it back): another identity, and the journal names the file.
  const auto refused_naming = [&](const std::string& name) {
    const SweepSpec after = spec();
    EXPECT_NE(after.identity(), before.identity()) << name;
    try {
      (void)SweepJournal(out, sha256_hex(after.identity()), after.episode_count(), after.identity_items());
      ADD_FAILURE() << "a sweep whose " << name << " changed was resumed";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "<output>");
      EXPECT_NE(e.reason().find("changed since it began: " + (dir / name).string() + " ("), std::string::npos)
          << e.what();
      for (const auto& other : files)
        if (other != name) EXPECT_EQ(e.reason().find(other), std::string::npos) << "only " << name << " changed: " << e.what();
    }
  };
  write_pgm(17);
  refused_naming("m.pgm");
  write_pgm(16);
  std::ofstream(dir / "m.yaml", std::ios::app) << "negate: 0\n";
  refused_naming("m.yaml");
  std::ofstream(dir / "m.yaml", std::ios::trunc) << "image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n";
  std::ofstream(dir / "s.csv", std::ios::trunc) << csv + "9.0,2.0,1,a,-60,200\n";
  refused_naming("s.csv");
  std::ofstream(dir / "s.csv", std::ios::trunc) << csv;
  std::ofstream(dir / "n.csv", std::ios::trunc) << "node,x_m,y_m,z_m\na,5,4,2.5\n";
  refused_naming("n.csv");
  std::ofstream(dir / "n.csv", std::ios::trunc) << "node,x_m,y_m,z_m\na,5,4,2\n";
  // Everything back as it was: the same sweep, resumed.
  EXPECT_EQ(spec().identity(), before.identity());
  EXPECT_NO_THROW((void)SweepJournal(out, sha256_hex(before.identity()), before.episode_count(), before.identity_items()));
  fs::remove_all(dir);
}

TEST(Confidence, NormalQuantileAndWilsonClosedForms) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.001), -3.090232306167813, 1e-11);
  // k = 0: the upper bound is z^2 / (n + z^2) exactly.
  const double z = 1.959963984540054;
  const auto none = wilson_interval(0, 10);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(wilson_interval(10, 10).hi, 1.0);
  EXPECT_NEAR(none.hi, z * z / (10 + z * z), 1e-12);
  // Symmetry: the interval of n - k is the mirror of that of k.
  const auto a = wilson_interval(7, 40), b = wilson_interval(33, 40);
  EXPECT_NEAR(a.lo, 1 - b.hi, 1e-12);
  EXPECT_NEAR(a.hi, 1 - b.lo, 1e-12);
  EXPECT_LT(a.lo, 7.0 / 40);
  EXPECT_GT(a.hi, 7.0 / 40);
}

// Coverage of the true median of N(0, 1) by the bootstrap interval from 51 draws: near the nominal
// 0.95, within 3 binomial standard errors of the reps (plus the method's own small-sample deficit,
// allowed 0.03), for three seeds.
TEST(Confidence, BootstrapMedianIntervalCoversNearNominal) {
  constexpr int kReps = 200;
  const double se = std::sqrt(0.95 * 0.05 / kReps);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    int covered = 0;
    for (int rep = 0; rep < kReps; ++rep) {
      std::vector<double> x(51);
      for (auto& v : x) v = rng.normal();
      const auto ci = bootstrap_quantile_interval(x, 0.5, derive_seed(seed, static_cast<std::uint64_t>(rep)), 500);
      covered += ci.lo <= 0.0 && 0.0 <= ci.hi;
    }
    const double coverage = covered / static_cast<double>(kReps);
    EXPECT_GT(coverage, 0.95 - 0.03 - 3 * se) << "seed " << seed;
    EXPECT_LE(coverage, 1.0);
  }
  // Deterministic from its seed; +inf values are valid.
  const std::vector<double> v{1, 2, 3, std::numeric_limits<double>::infinity()};
  const auto c1 = bootstrap_quantile_interval(v, 0.5, 9), c2 = bootstrap_quantile_interval(v, 0.5, 9);
  EXPECT_EQ(c1.lo, c2.lo);
  EXPECT_EQ(c1.hi, c2.hi);
}

}  // namespace
}  // namespace rftaxis::experiment
