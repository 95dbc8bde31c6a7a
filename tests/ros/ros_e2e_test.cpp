// End to end on a real rosmaster: rftaxis_fake_robot + rftaxis_ros (fake_robot.launch, simulated
// time 20x the wall clock) on examples/ros/office.yaml, episodes 0..5 of its seed. An episode
// succeeds when the reported estimate, mapped to the world by the robot's odometry, AND the robot's
// true final position (the fake robot's ground truth, after its last move) both lie within the
// scenario's success radius of the node, and it ends `arrived` where the simulator (`rftaxis simulate`
// on the same file, the same episodes) arrives. At least 4 of the 6 worlds must succeed, each within
// a wall-clock limit, and no move of any episode may be clipped by the step guard (issue 26, item 2).
// Episode 0 is recorded with `rosbag record` for ros_bag_test (fixture ros_e2e_bag).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "ros_graph.hpp"

namespace rftaxis::ros_test {
namespace {

constexpr int kEpisodes = 6;
constexpr int kRequiredSuccesses = 4;  // the stated fraction: two thirds
constexpr double kTimeScale = 20.0;
constexpr double kWallLimitPerEpisode_s = 60.0;  // the scenario's time budget is 600 s: 30 s at 20x

struct Outcome {
  int episode = 0;
  bool done = false, success = false, simulator_arrived = false;
  double error_m = NAN, final_error_m = NAN, sim_s = 0, wall_s = 0, clipped = NAN;
  std::string termination, status;
  Watch::Counts counts;
};

// `rftaxis simulate` on the same scenario: episode -> arrived (the `arrived` column of --episodes).
std::map<int, bool> simulator_arrivals(const std::string& scenario, int episodes, const std::string& dir) {
  const std::string csv = dir + "/simulator_episodes.csv";
  const std::string command = std::string("'") + RFTAXIS_CLI + "' simulate --scenario '" + scenario + "' --runs " +
                              std::to_string(episodes) + " --episodes '" + csv + "' > '" + dir + "/simulator.out' 2>&1";
  if (std::system(command.c_str()) != 0) return {};
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  int arrived_column = -1, column = 0;
  {
    std::istringstream header(line);
    for (std::string name; std::getline(header, name, ','); ++column)
      if (name == "arrived") arrived_column = column;
  }
  std::map<int, bool> out;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    if (arrived_column < 0 || static_cast<int>(cells.size()) <= arrived_column) return {};
    out[std::stoi(cells[0])] = cells[static_cast<std::size_t>(arrived_column)] == "1";
  }
  return out;
}

// The published RssiMulti messages, one row per entry: msg, stamp, mac, value (round trip).
void write_published(const std::vector<wifi_sensor::RssiMulti>& messages, const std::string& file) {
  std::ofstream out(file);
  out << "message,entry_sec,entry_nsec,their_mac,values\n";
  for (std::size_t i = 0; i < messages.size(); ++i)
    for (const auto& e : messages[i].data) {
      out << i << ',' << e.header.stamp.sec << ',' << e.header.stamp.nsec << ',' << e.their_mac_addr << ',';
      for (std::size_t j = 0; j < e.rssi.size(); ++j) {
        char v[32];
        std::snprintf(v, sizeof v, "%.9g", static_cast<double>(e.rssi[j]));
        out << (j ? ";" : "") << v;
      }
      out << '\n';
    }
}

TEST(RosEndToEnd, FakeRobotEpisodesLandWithinTheSuccessRadius) {
  const std::string dir = RFTAXIS_ROS_TEST_DIR "/e2e";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Master master(dir);
  if (!init_test_node("rftaxis_e2e_test")) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();

  const std::map<int, bool> simulator =
      simulator_arrivals(RFTAXIS_SOURCE_DIR "/examples/ros/office.yaml", kEpisodes, dir);
  ASSERT_EQ(simulator.size(), static_cast<std::size_t>(kEpisodes))
      << "rftaxis simulate failed: see " << dir << "/simulator.out";

  std::vector<Outcome> outcomes;
  for (int k = 0; k < kEpisodes; ++k) {
    Outcome o;
    o.episode = k;
    o.simulator_arrived = simulator.at(k);
    const std::string tag = dir + "/episode" + std::to_string(k);
    auto watch = std::make_unique<Watch>(nh);
    std::unique_ptr<Child> recorder;
    if (k == 0)
      recorder = std::make_unique<Child>(
          std::vector<std::string>{RFTAXIS_ROSBAG, "record", "-O", dir + "/episode0.bag", "/rssi", "/odom", "/cmd_vel",
                                   "/rftaxis_ros/estimate", "/rftaxis_fake_robot/ground_truth", "__name:=recorder"},
          tag + "_rosbag.log");
    const auto start = std::chrono::steady_clock::now();
    auto launch = launch_fake_robot({"episode:=" + std::to_string(k), "time_scale:=" + std::to_string(kTimeScale),
                                     "wait_for_subscribers:=" + std::to_string(k == 0 ? 3 : 2),
                                     "readings_log:=" + (k == 0 ? dir + "/episode0_readings.csv" : std::string())},
                                    tag + "_launch.log");
    o.done =
        watch->wait_for([&] { return watch->done() || !launch->running(); }, kWallLimitPerEpisode_s) && watch->done();
    o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The last status and estimate arrive with done; give them a moment.
    watch->wait_for([&] { return !watch->status_field("termination").empty() && watch->estimate(); }, 5.0);
    o.termination = watch->status_field("termination");
    o.sim_s = watch->status_number("t");
    o.clipped = watch->status_number("clipped");
    o.status = watch->status();
    const auto info = watch->info();
    const auto world = estimate_in_world(*watch);
    const auto truth = watch->truth_path();
    if (world && !truth.empty() && info.count("optimum_x")) {
      const Vec2 optimum(std::stod(info.at("optimum_x")), std::stod(info.at("optimum_y")));
      const double radius = std::stod(info.at("success_radius_m"));
      o.error_m = (*world - optimum).norm();
      o.final_error_m = (truth.back().p - optimum).norm();  // where the robot really stopped
      o.success = o.done && o.error_m <= radius && o.final_error_m <= radius &&
                  (!o.simulator_arrived || o.termination == "arrived");
    }
    launch->stop(15.0);
    if (recorder) recorder->stop(15.0);
    o.counts = watch->counts();
    if (k == 0) write_published(watch->rssi_messages(), dir + "/episode0_published.csv");
    watch.reset();
    outcomes.push_back(o);
    std::printf(
        "episode %d: %s, %s (simulator: %s), estimate error %.3f m, true final position %.3f m off, %.0f clipped, "
        "%.1f s simulated in %.1f s wall; messages: rssi %ld, odom %ld, cmd_vel %ld, clock %ld, ground truth %ld, "
        "status %ld\n",
        k, o.success ? "success" : "FAILURE", o.termination.c_str(), o.simulator_arrived ? "arrived" : "not arrived",
        o.error_m, o.final_error_m, o.clipped, o.sim_s, o.wall_s, o.counts.rssi, o.counts.odom, o.counts.cmd_vel,
        o.counts.clock, o.counts.truth, o.counts.status);
    std::printf("  last status: %s\n", o.status.c_str());
    std::fflush(stdout);
  }
  int successes = 0;
  double wall = 0, sim = 0;
  long messages = 0;
  for (const auto& o : outcomes) {
    successes += o.success ? 1 : 0;
    wall += o.wall_s;
    sim += o.sim_s;
    messages += o.counts.rssi + o.counts.odom + o.counts.cmd_vel + o.counts.clock + o.counts.truth + o.counts.status;
    EXPECT_LE(o.wall_s, kWallLimitPerEpisode_s) << "episode " << o.episode;
    // The step guard is derived from the scenario's longest single move: nothing may be clipped.
    EXPECT_EQ(o.clipped, 0.0) << "episode " << o.episode << ": a move was clipped by the step guard";
  }
  std::printf("summary: %d of %d episodes within the success radius; %.1f s simulated in %.1f s wall; %ld messages\n",
              successes, kEpisodes, sim, wall, messages);
  RecordProperty("successes", successes);
  RecordProperty("wall_s", static_cast<int>(std::lround(wall)));
  EXPECT_GE(successes, kRequiredSuccesses);
  EXPECT_TRUE(std::filesystem::exists(dir + "/episode0.bag"));
  spinner.stop();
  ros::shutdown();
}

}  // namespace
}  // namespace rftaxis::ros_test
