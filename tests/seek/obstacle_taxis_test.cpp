// Continuous taxis at obstacles (issue 12): boundary following, the gradient bug's way, with a rule
// against endless circling; no episode may end pinned to a wall because of the controller.
//
// Success-rate claims are binomial. The issue's target for continuous taxis is a success rate of
// 0.95; with n = 16 seeds the test asserts at least 12 successes (75 %). If the true rate were
// 0.95 the test would fail with probability P(X <= 11 | n = 16, p = 0.95) = 8.5e-4; a controller
// no better than a coin (p = 0.5) passes with probability P(X >= 12 | 16, 0.5) = 0.038. The worlds
// are radio-simple on purpose (no shadowing, no fading, 1 dB receiver noise, no quantisation):
// what is tested is the obstacle handling, not the peak finding.
#include <gtest/gtest.h>

#include "testing_seed.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "../support/clearance_check.hpp"
#include "rftaxis/core/units.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/robot/simulated_robot.hpp"
#include "rftaxis/seek/continuous.hpp"

namespace rftaxis::experiment {
namespace {

using rftaxis::testing::testing_seed;

constexpr int kSeeds = 16, kMinSuccesses = 12;

const char* kQuietRadio = R"(radio:
  frequency_hz: 2.4e9
  path_loss: {model: log_distance, exponent: 3.0, reference_distance_m: 1.0, reference_loss_db: 40.0}
  fading: {model: none}
  noise_sigma_db: 1.0
  quantization_db: 0
  packet_rate_hz: 30.0
)";

std::string scenario(const std::string& bounds, const std::string& walls, const std::string& node,
                     const std::string& start) {
  std::ostringstream y;
  y << "seed: 1\nworld:\n  dimensions: 2\n  bounds: " << bounds << "\n  walls:\n" << walls << kQuietRadio
    << "nodes:\n  - {name: target, position: " << node << ", tx_power_dbm: 20.0}\n"
    << "robot: {platform: ground, start: " << start << ", speed_mps: 0.5, motor_noise: 0.02, radius_m: 0.2}\n"
    << "taxis: {algorithm: continuous, distance_budget_m: 400}\nobjective: {seek: target}\nsuccess_radius_m: 1.0\n";
  return y.str();
}

struct Outcome {
  int successes = 0, met_obstacle = 0, arrived = 0;
  double worst_margin = 1e9;
};

// Runs kSeeds episodes; checks per episode that the true path keeps clear (independent distance,
// 1e-6 m as in maze_property_test), that it crossed no wall, that the path is finite (within the
// distance budget plus the final drive to the estimate) and that it did not end pinned to a wall:
// the final clearance from every wall and bound exceeds r + `free_m`. Away from walls free_m is
// robot::kContactRelease_m (5 cm: the distance that ends a contact, so the robot is not in
// contact: its last move, the drive to its estimate, was not stopped by a wall). In the rooms the
// estimate of a node on a wall or in a corner may itself lie a few cm from the wall; there free_m
// is 1 cm: the robot is not pressed against it (a robot stopped by a wall backs off 10 cm).
Outcome run(const Scenario& s, std::uint64_t master, double free_m = robot::kContactRelease_m) {
  const auto floor = make_floor(s);
  testing::Obstacles obstacles{s.world.barriers, {}, s.world.bounds_min, s.world.bounds_max, 2, s.robot.radius_m};
  Outcome out;
  for (int k = 0; k < kSeeds; ++k) {
    Trace trace;
    const EpisodeResult r = run_scenario_episode(s, master, static_cast<std::uint64_t>(k), &trace, floor.get());
    std::vector<Vec3> path;
    for (const auto& m : trace.moves) path.push_back(m.true_position);
    const double margin = testing::worst_clearance_margin(obstacles, path);
    out.worst_margin = std::min(out.worst_margin, margin);
    EXPECT_GE(margin, -1e-6) << "episode " << k;
    EXPECT_EQ(r.wall_crossings, 0) << "episode " << k;
    // The budget, the way back to an accepted estimate along the robot's own path (at most
    // history_m), and the drive to the estimate.
    EXPECT_LT(r.path_length_m, s.taxis.distance_budget_m + seek::ContinuousOptions{}.history_m +
                                   2.0 * (s.world.bounds_max - s.world.bounds_min).norm())
        << "episode " << k;
    const Vec3 end = path.back();
    const double clearance = floor->plan.clearance_m(end, 10.0);
    EXPECT_GT(clearance, s.robot.radius_m + free_m)
        << "episode " << k << " ended pinned to a wall at " << end.transpose() << " (" << r.termination << ")";
    out.successes += r.success ? 1 : 0;
    out.arrived += r.arrived ? 1 : 0;
    out.met_obstacle += r.contacts > 0 ? 1 : 0;
  }
  return out;
}

// A 20 m x 14 m floor cut by a blocking wall y = 7 with one 2 m door at x in [13, 15]; the node
// 4 m north of the wall, the start 4 m south of it: the gradient points straight into the wall.
TEST(ObstacleTaxis, ContinuousFindsTheDoorOfALongWall) {
  const std::string walls =
      "    - {from: [0, 7], to: [13, 7], loss_db: 3}\n"
      "    - {from: [15, 7], to: [20, 7], loss_db: 3}\n";
  const Scenario s = parse_scenario(scenario("{min: [0, 0], max: [20, 14]}", walls, "[5, 11]", "[5, 3]"), "door.yaml");
  const Outcome o = run(s, testing_seed(1));
  EXPECT_GE(o.successes, kMinSuccesses) << "of " << kSeeds;
  // Every robot must have met the wall (the straight line to the node runs through it).
  EXPECT_EQ(o.met_obstacle, kSeeds);
}

// A free-standing 2 m x 2 m square between start and node: the robot meets its face head-on,
// follows round it and seeks on when the face no longer faces its way (the exit rule), instead of
// circling it (a finite path, and arrival).
TEST(ObstacleTaxis, ContinuousGetsRoundASquareObstacle) {
  const std::string walls =
      "    - {from: [7, 5], to: [9, 5], loss_db: 3}\n"
      "    - {from: [9, 5], to: [9, 7], loss_db: 3}\n"
      "    - {from: [9, 7], to: [7, 7], loss_db: 3}\n"
      "    - {from: [7, 7], to: [7, 5], loss_db: 3}\n";
  const Scenario s = parse_scenario(scenario("{min: [0, 0], max: [16, 12]}", walls, "[13, 6]", "[3, 6]"), "square.yaml");
  const Outcome o = run(s, testing_seed(2));
  EXPECT_GE(o.successes, kMinSuccesses) << "of " << kSeeds;
  EXPECT_GE(o.arrived, kMinSuccesses) << "of " << kSeeds;
  // Most robots must have met the square (it covers the straight line; the weave may graze past).
  EXPECT_GE(o.met_obstacle, kMinSuccesses) << "of " << kSeeds;
}

// Rooms (issue 25): a room bounded by its blocking walls, the node where access points hang. The
// same binomial bound (12 of 16) and the same per-episode checks (clear path, no crossing, finite,
// not ended pressed against a wall: a robot stopped by the wall on its way to the estimate backs
// off). A room of side a x b with its walls on [0, a] x [0, b]; the bounds 0.5 m beyond them, so
// that a node inside a wall lies in the world.
constexpr double kNotPressed_m = 0.01;
constexpr int kMinOnWall = 28, kMinOnWallArrivals = 44;

std::string room(double a, double b, const std::string& extra_walls, const std::string& node, const std::string& start) {
  std::ostringstream w;
  w << "    - {from: [0, 0], to: [" << a << ", 0], loss_db: 8}\n"
    << "    - {from: [" << a << ", 0], to: [" << a << ", " << b << "], loss_db: 8}\n"
    << "    - {from: [" << a << ", " << b << "], to: [0, " << b << "], loss_db: 8}\n"
    << "    - {from: [0, " << b << "], to: [0, 0], loss_db: 8}\n"
    << extra_walls;
  std::ostringstream bounds;
  bounds << "{min: [-0.5, -0.5], max: [" << a + 0.5 << ", " << b + 0.5 << "]}";
  return scenario(bounds.str(), w.str(), node, start);
}

// A node 3 cm inside the north wall, in rooms of 4 x 4, 6 x 5 and 12 x 8 m: the peak is heard from
// one side only, and the climb ends pressed against the wall. Before issue 25 the robot followed
// the wall round the room until its budget ended (0 of 16 in the 12 x 8 room). The 48 episodes
// are pooled: measured on seeds 1-8 the robot declared arrival in 48 of 48 and ended within 1 m in
// 33-39 of 48 (rate 0.74; 14-16 of 16 in the small rooms, 4-10 in the 12 x 8 m one, where the fit
// on one side of a 1 m flat top places the node up to 1.7 m into the room: docs/continuous.md).
// Asserted: at least 28 successes, which fails with probability P(X <= 27 | 48, 0.74) = 0.006 at
// that rate and passes a coin-flip controller with 0.16; and at least 44 arrivals
// (P(X <= 43 | 48, 0.98) = 0.003).
TEST(RoomTaxis, ContinuousFindsANodeOnAWall) {
  const struct {
    double a, b;
    const char* node;
    const char* start;
  } rooms[] = {{4, 4, "[2, 4.03]", "[0.6, 0.6]"}, {6, 5, "[3, 5.03]", "[0.8, 0.8]"}, {12, 8, "[9, 8.03]", "[1, 1]"}};
  std::uint64_t salt = 10;
  int successes = 0, arrived = 0;
  for (const auto& r : rooms) {
    const Scenario s = parse_scenario(room(r.a, r.b, "", r.node, r.start), "room.yaml");
    const Outcome o = run(s, testing_seed(salt++), kNotPressed_m);
    successes += o.successes, arrived += o.arrived;
  }
  EXPECT_GE(successes, kMinOnWall) << "of " << 3 * kSeeds;
  EXPECT_GE(arrived, kMinOnWallArrivals) << "of " << 3 * kSeeds;
}

// A node 0.3 m from both walls of a corner, in a 4 x 4 and a 10 x 7 m room, the robot starting in
// the opposite corner: wedged in the corner the climb cannot go on, and the ring of the peak check
// can cover a quarter of its circle only.
TEST(RoomTaxis, ContinuousFindsANodeInACorner) {
  const struct {
    double a, b;
    const char* node;
    const char* start;
  } rooms[] = {{4, 4, "[3.7, 3.7]", "[0.6, 0.6]"}, {10, 7, "[0.3, 0.3]", "[9, 6]"}};
  std::uint64_t salt = 20;
  for (const auto& r : rooms) {
    const Scenario s = parse_scenario(room(r.a, r.b, "", r.node, r.start), "corner.yaml");
    const Outcome o = run(s, testing_seed(salt++), kNotPressed_m);
    EXPECT_GE(o.successes, kMinSuccesses) << "of " << kSeeds << " in the " << r.a << " x " << r.b << " m room";
    EXPECT_GE(o.arrived, kMinSuccesses) << "of " << kSeeds << " in the " << r.a << " x " << r.b << " m room";
  }
}

// Two 6 x 6 m rooms joined by a 1.5 m door, the node in the far room: the ring of the peak check
// passes the door, and the robot must come back to its estimate the way it went (its own path),
// not straight through the partition.
TEST(RoomTaxis, ContinuousFindsANodeBehindADoor) {
  const std::string partition =
      "    - {from: [6, 0], to: [6, 1], loss_db: 5}\n"
      "    - {from: [6, 2.5], to: [6, 6], loss_db: 5}\n";
  const Scenario s = parse_scenario(room(12, 6, partition, "[10, 4]", "[2, 4]"), "door.yaml");
  const Outcome o = run(s, testing_seed(30), kNotPressed_m);
  EXPECT_GE(o.successes, kMinSuccesses) << "of " << kSeeds;
  EXPECT_GE(o.arrived, kMinSuccesses) << "of " << kSeeds;
}

}  // namespace
}  // namespace rftaxis::experiment

namespace rftaxis::seek {
namespace {

// The circling guard. The node inside a sealed box (a radio-transparent blocking box, so the
// gradient always points into it): a follower without the guard would circle the box for ever.
// The box is 8 m across, so the peak the climb finds on its face (4 m from the node) is no sharp
// peak and is rejected, and the robot follows the box (issue 25: it follows a wall only after a
// peak on it was rejected). The guard leaves the wall after follow_limit_m of following, when back
// where it met the wall, or at a third meeting there. Checked on the true path: every stretch spent
// hugging the box (centre within r + 0.5 m of it) is shorter than follow_limit_m plus one lap of
// the hugging band (32 m + 2 pi 0.7 m: the guard may notice a lap late by at most a lap) plus the
// climb and peak check on the face before the following (below), the robot
// keeps leaving and meeting the wall again (walls_followed >= 2), and the run ends within its budget.
TEST(ObstacleTaxis, ContinuousDoesNotCircleAnObstacleForEver) {
  radio::ChannelSpec spec;
  spec.path_loss = radio::LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.nodes = {{"n", Vec3(12, 8, 0), 20.0}};
  const auto channel = radio::Channel::realize(spec, 1);
  const radio::MeasurementSpec quiet{1.0, 0.0, -120.0, 30.0, 0.0};
  const std::vector<world::Barrier> box = {{Vec2(8, 4), Vec2(16, 4)}, {Vec2(16, 4), Vec2(16, 12)},
                                           {Vec2(16, 12), Vec2(8, 12)}, {Vec2(8, 12), Vec2(8, 4)}};
  const double r = 0.2;
  const world::FloorPlan floor(box, Vec3(0, 0, 0), Vec3(24, 16, 0), 2, r);
  const testing::Obstacles obstacles{box, {}, Vec3(0, 0, 0), Vec3(24, 16, 0), 2, r};
  ContinuousOptions o;
  o.window_m = 6.0;
  o.weave_amplitude_m = 0.2;
  o.weave_period_m = 6.0;
  o.max_path_m = 150.0;
  o.min_prominence_db = 6.0;  // the scenario default: the check that rejects the face's peak
  const double lap = 32.0 + 2.0 * kPi * (r + 0.5);
  // Before it follows, the robot may hug the face while it climbs to the peak there, orbits it and
  // drives the part of the peak check's ring that the box leaves free: at most estimate_path_m plus
  // the ring's circumference (the climb's slide along the face ends within a window of path).
  const double climb = o.window_m + o.estimate_path_m + 2.0 * kPi * o.prominence_radius_m;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    robot::PlatformSpec platform;
    robot::SimulatedRobot robot(channel, quiet, platform, floor, Vec3(3, 8, 0), derive_seed(seed, 1), derive_seed(seed, 2));
    std::vector<Vec3> path{robot.truth().position};
    robot.set_move_observer([&](double, const Vec3& p, const Vec3&) { path.push_back(p); });
    Rng rng(derive_seed(seed, 3));
    const ContinuousResult res = run_continuous(SeekObjective{0}, o, robot, robot, rng);
    EXPECT_GE(res.walls_followed, 2) << "seed " << seed;
    EXPECT_LE(res.path_m, o.max_path_m + 20.0) << "seed " << seed;
    EXPECT_GE(testing::worst_clearance_margin(obstacles, path), -1e-6) << "seed " << seed;
    testing::Obstacles only_box = obstacles;
    only_box.bounds_min = Vec3::Constant(-1e9), only_box.bounds_max = Vec3::Constant(1e9);
    double stretch = 0.0, longest = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const double clearance = testing::worst_clearance_margin(only_box, {path[i - 1], path[i]}) + r;
      stretch = clearance < r + 0.5 ? stretch + (path[i] - path[i - 1]).norm() : 0.0;
      longest = std::max(longest, stretch);
    }
    EXPECT_LT(longest, o.follow_limit_m + lap + climb) << "seed " << seed << ": hugged the box for " << longest << " m";
    EXPECT_GT(longest, 1.0) << "seed " << seed << ": never followed the box";
  }
}

}  // namespace
}  // namespace rftaxis::seek
