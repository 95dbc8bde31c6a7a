// Issue 12, "What it must show": every algorithm's episodes on maze-like worlds, built as scenarios
// (YAML through parse_scenario) and run by the scenario runner with a full trace: no straight piece
// of any true trajectory comes within robot.radius_m of a blocking wall or panel, of a blocked map
// cell (occupied or unknown) or of the bounds, checked by an independent exact segment distance
// (tests/support/clearance_check.hpp); the runner's own count of wall crossings is 0; every
// episode ends (with a termination reason and a finite path).
//
// Tolerance: 1e-6 m on distances. The simulator stops a disc FloorPlan::skin_m = 1e-6 m short of
// contact, so a correct trajectory has margin >= +1e-6 m up to rounding; -1e-6 m leaves room for
// the rounding of a few metre-scale operations (~1e-15 m) and still catches a robot that enters
// an obstacle by a micrometre (checked by hand: a simulator letting the disc 2 um past contact
// fails every world here). Budgets (iterations, distance) are cut so that the whole test runs in a
// few seconds on one core. So that the property is exercised: the bump-driven algorithms
// (chemotaxis, continuous) must meet obstacles (contacts > 0 in each world), and the maze makes
// the navigating ones plan round walls (its geodesic is more than twice the straight distance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "../support/clearance_check.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::experiment {
namespace {

// ---- The worlds ----

// A 15 m x 12 m floor: a lattice of 3 m cells whose inner edges carry, at random (fixed seed),
// 1.6 m wall stubs centred on the edge (gaps of 0.7 m at each lattice node, wide enough for the
// planner's inflated robot, so every cell connects), plus two long walls without gaps that make it
// a maze: y = 6 from x = 0 to 12 (the way north is the 3 m door at x > 12) and x = 6 from y = 6 to
// 9 (the way back west is the 3 m door at y > 9). Start in the south-west, node in the north-west:
// the geodesic is about three times the straight line.
std::string maze_walls(std::uint64_t seed) {
  std::ostringstream y;
  y << "  walls:\n";
  auto wall = [&](double x0, double y0, double x1, double y1) {
    y << "    - {from: [" << x0 << ", " << y0 << "], to: [" << x1 << ", " << y1 << "], loss_db: 3}\n";
  };
  wall(0, 6, 12, 6);
  wall(6, 6, 6, 9);
  std::uint64_t state = seed;
  auto coin = [&] {  // a fixed LCG (Knuth's MMIX constants): the maze does not depend on a library
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (state >> 33) % 2 == 0;
  };
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j <= 4; ++j) {
      // Horizontal edge (3i, 3j) - (3i + 3, 3j), inner lines only, not on the long wall.
      if (j >= 1 && j <= 3 && !(j == 2 && i < 4) && coin()) wall(3 * i + 0.7, 3 * j, 3 * i + 2.3, 3 * j);
    }
  for (int i = 1; i <= 4; ++i)
    for (int j = 0; j < 4; ++j) {
      // Vertical edge (3i, 3j) - (3i, 3j + 3), not on the long wall x = 6, y in [6, 9].
      if (!(i == 2 && j == 2) && coin()) wall(3 * i, 3 * j + 0.7, 3 * i, 3 * j + 2.3);
    }
  return y.str();
}

const char* kRadio = R"(radio:
  frequency_hz: 2.4e9
  path_loss: {model: log_distance, exponent: 3.0, reference_distance_m: 1.0, reference_loss_db: 40.0}
  fading: {model: multipath, paths: 12, rician_k: 0.0}
  noise_sigma_db: 2.0
  quantization_db: 1.0
  packet_rate_hz: 30.0
)";

std::string maze_scenario(std::uint64_t seed) {
  std::ostringstream y;
  y << "seed: " << seed << "\nworld:\n  dimensions: 2\n  bounds: {min: [0, 0], max: [15, 12]}\n" << maze_walls(seed)
    << kRadio << "nodes:\n  - {name: target, position: [1.5, 10.5], tx_power_dbm: 20.0}\n"
    << "robot: {platform: ground, start: [1.5, 1.5], speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}\n"
    << "taxis: {algorithm: fdsa, gains: {a: 4.0, A: 5, alpha: 0.602, h: 0.5, gamma: 0.101}, max_step_m: 2.0}\n"
    << "objective: {seek: target}\nsuccess_radius_m: 1.0\n";
  return y.str();
}

// A map_server map over the same floor: 60 x 48 cells of 0.25 m, written as PGM P5 (row 0 on top).
// Occupied (black, 0): a wall y in [6, 6.25) for x < 11 (door beyond), a 2 m x 1 m table at
// (7..9, 2..3), a pillar at (12, 9); unknown (grey, 128: occupancy 0.5, between the thresholds): a
// 1.5 m x 1 m patch at (3..4.5, 8..9), which blocks the robot as well. One explicit blocking wall
// x = 4, y in [0, 4] is added by the scenario (maps and walls combine).
struct MapFiles {
  std::filesystem::path dir, yaml;
  std::vector<std::pair<Vec2, Vec2>> blocked;  // cell squares, for the independent check
};

const MapFiles& map_files() {
  static const MapFiles files = [] {
    MapFiles f;
    f.dir = std::filesystem::temp_directory_path() / ("rftaxis_maze_map_" + std::to_string(::getpid()));
    std::filesystem::create_directories(f.dir);
    constexpr int kW = 60, kH = 48;
    constexpr double kRes = 0.25;
    std::vector<unsigned char> cells(kW * kH, 254);  // by (x, y), y up
    auto fill = [&](double x0, double y0, double x1, double y1, unsigned char v) {
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          const double cx = (x + 0.5) * kRes, cy = (y + 0.5) * kRes;
          if (cx > x0 && cx < x1 && cy > y0 && cy < y1) cells[y * kW + x] = v;
        }
    };
    fill(0, 6, 11, 6.25, 0);
    fill(7, 2, 9, 3, 0);
    fill(11.75, 8.75, 12.25, 9.25, 0);
    fill(3, 8, 4.5, 9, 128);
    std::ofstream pgm(f.dir / "maze.pgm", std::ios::binary);
    pgm << "P5\n" << kW << " " << kH << "\n255\n";
    for (int row = 0; row < kH; ++row)
      for (int x = 0; x < kW; ++x) pgm.put(static_cast<char>(cells[(kH - 1 - row) * kW + x]));
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        if (cells[y * kW + x] != 254) f.blocked.push_back({Vec2(x * kRes, y * kRes), Vec2((x + 1) * kRes, (y + 1) * kRes)});
    f.yaml = f.dir / "maze.yaml";
    std::ofstream yaml(f.yaml);
    yaml << "image: maze.pgm\nresolution: 0.25\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    return f;
  }();
  return files;
}

std::string map_scenario() {
  std::ostringstream y;
  y << "seed: 5\nworld:\n  dimensions: 2\n  bounds: {min: [0, 0], max: [15, 12]}\n"
    << "  map: " << map_files().yaml.string() << "\n  map_loss_db: 6\n"
    << "  walls:\n    - {from: [4, 0], to: [4, 4], loss_db: 3}\n"
    << kRadio << "nodes:\n  - {name: target, position: [2, 10], tx_power_dbm: 20.0}\n"
    << "robot: {platform: ground, start: [1.5, 1.5], speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}\n"
    << "taxis: {algorithm: fdsa, gains: {a: 4.0, A: 5, alpha: 0.602, h: 0.5, gamma: 0.101}, max_step_m: 2.0}\n"
    << "objective: {seek: target}\nsuccess_radius_m: 1.0\n";
  return y.str();
}

// A flying robot in a 12 m x 10 m x 3 m hall: a full-height panel x = 4, y < 7 (door beyond), a low
// partition x = 8, y > 3, z < 1.5 (flown over, or gone round by a navigating robot), and a hanging
// panel y = 3, x > 8, z > 1 (flown under). Floor and ceiling bound z.
std::string flying_scenario() {
  return R"(seed: 9
world:
  dimensions: 3
  bounds: {min: [0, 0, 0], max: [12, 10, 3]}
  walls:
    - {from: [4, 0], to: [4, 7], loss_db: 5}
    - {from: [8, 3], to: [8, 8.5], loss_db: 3, z_min_m: 0, z_max_m: 1.5}
    - {from: [8, 3], to: [12, 3], loss_db: 3, z_min_m: 1.0, z_max_m: 3.0}
    - {from: [6, 5], to: [7, 5], loss_db: 3, z_min_m: 0.5, z_max_m: 2.5}
)" + std::string(kRadio) +
         R"(nodes:
  - {name: target, position: [10, 6, 1.5], tx_power_dbm: 20.0}
robot: {platform: flying, start: [2, 2, 1], speed_mps: 0.5, motor_noise: 0.02, hover_jitter_m: 0.1, radius_m: 0.2}
taxis: {algorithm: fdsa, gains: {a: 4.0, A: 5, alpha: 0.602, h: 0.5, gamma: 0.101}, max_step_m: 2.0}
objective: {seek: target}
success_radius_m: 1.0
)";
}

// ---- The algorithms, with budgets cut for time ----

struct Algorithm {
  std::string name;
  std::vector<Override> overrides;
};

std::vector<Algorithm> algorithms() {
  return {
      {"fdsa/central_difference",
       {{"taxis.algorithm", "fdsa"}, {"taxis.estimator", "central_difference"}, {"taxis.iterations", "10"}}},
      {"fdsa/linear_fit", {{"taxis.algorithm", "fdsa"}, {"taxis.estimator", "linear_fit"}, {"taxis.iterations", "10"}}},
      {"spsa", {{"taxis.algorithm", "spsa"}, {"taxis.iterations", "20"}}},
      {"rdsa", {{"taxis.algorithm", "rdsa"}, {"taxis.iterations", "20"}}},
      {"chemotaxis", {{"taxis.algorithm", "chemotaxis"}, {"taxis.iterations", "12"}, {"taxis.chemotaxis.run_length_m", "1.0"}}},
      {"continuous", {{"taxis.algorithm", "continuous"}, {"taxis.distance_budget_m", "80"}}},
  };
}

// ---- The check ----

testing::Obstacles obstacles_of(const Scenario& s, const std::vector<std::pair<Vec2, Vec2>>& boxes) {
  testing::Obstacles o;
  o.barriers = s.world.barriers;  // the blocking walls as the scenario declared them (not the map's outline)
  o.boxes = boxes;
  o.bounds_min = s.world.bounds_min;
  o.bounds_max = s.world.bounds_max;
  o.dimensions = s.world.dimensions;
  o.radius_m = s.robot.radius_m;
  return o;
}

struct Totals {
  long episodes = 0, contacts = 0;
};

void check_episodes(const std::string& world, const std::string& yaml, const std::vector<std::pair<Vec2, Vec2>>& boxes,
                    int episodes, std::size_t expected_walls) {
  for (const Algorithm& a : algorithms()) {
    SCOPED_TRACE(world + ", " + a.name);
    const Scenario s = parse_scenario(yaml, world + ".yaml", a.overrides);
    ASSERT_EQ(s.world.barriers.size(), expected_walls);
    const auto floor = make_floor(s);
    const testing::Obstacles obstacles = obstacles_of(s, boxes);
    long contacts = 0;
    for (int k = 0; k < episodes; ++k) {
      Trace trace;
      const EpisodeResult r = run_scenario_episode(s, s.seed, static_cast<std::uint64_t>(k), &trace, floor.get());
      EXPECT_EQ(r.wall_crossings, 0) << "episode " << k;
      EXPECT_FALSE(r.termination.empty()) << "episode " << k;
      EXPECT_TRUE(std::isfinite(r.path_length_m) && std::isfinite(r.time_s)) << "episode " << k;
      std::vector<Vec3> path;
      for (const auto& m : trace.moves) path.push_back(m.true_position);
      ASSERT_GE(path.size(), 2u) << "episode " << k << ": the robot never moved";
      std::size_t where = 0;
      const double margin = testing::worst_clearance_margin(obstacles, path, &where);
      EXPECT_GE(margin, -1e-6) << "episode " << k << ": the robot's disc came within " << -margin
                               << " m inside an obstacle at " << path[where].transpose();
      contacts += r.contacts;
      EXPECT_EQ(static_cast<std::size_t>(r.contacts), trace.contacts.size());
    }
    // Goto algorithms navigate around walls (contacts only from drift); the others bump into them.
    const bool navigates = s.taxis.algorithm != TaxisSpec::Algorithm::kChemotaxis &&
                           s.taxis.algorithm != TaxisSpec::Algorithm::kContinuous;
    if (!navigates) {
      EXPECT_GT(contacts, 0) << "the world never touched the robot: the test checks nothing";
    }
  }
}

TEST(MazeProperty, EveryAlgorithmKeepsClearOfTheWallsOfAStubMaze) {
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    const std::string yaml = maze_scenario(seed);
    const Scenario s = parse_scenario(yaml, "maze.yaml");
    // The maze makes the robot detour: the geodesic to the node is much longer than the straight line.
    const auto floor = make_floor(s);
    const auto geodesic = floor->planner.geodesic_to_disc_m(s.robot.start.head<2>(), Vec2(1.5, 10.5), 1.0);
    ASSERT_TRUE(geodesic);
    EXPECT_GT(*geodesic, 2.0 * (9.0 - 1.0));
    check_episodes("maze" + std::to_string(seed), yaml, {}, 5, s.world.barriers.size());
  }
}

TEST(MazeProperty, EveryAlgorithmKeepsClearOfTheBlockedCellsOfAMap) {
  const std::string yaml = map_scenario();
  const Scenario s = parse_scenario(yaml, "map.yaml");
  ASSERT_TRUE(s.world.map_grid);
  // The map as read is the map written: every blocked cell of the reader is one the test wrote.
  std::size_t blocked = 0;
  for (const auto c : s.world.map_grid->cells) blocked += c != world::Occupancy::kFree ? 1 : 0;
  ASSERT_EQ(blocked, map_files().blocked.size());
  check_episodes("map", yaml, map_files().blocked, 5, 1);
  std::filesystem::remove_all(map_files().dir);  // read once, at parse_scenario
}

TEST(MazeProperty, EveryAlgorithmKeepsClearOfThePanelsOfAFlyingWorld) {
  check_episodes("flying", flying_scenario(), {}, 4, 4);
}

}  // namespace
}  // namespace rftaxis::experiment
