// End to end on a real rosmaster: rftaxis_fake_robot + rftaxis_ros (fake_robot.launch, simulated
// time 20x the wall clock) on examples/ros/office.yaml, episodes 0..5 of its seed. Asserts that the
// reported estimate, mapped to the world by the robot's odometry, lands within the scenario's
// success radius of the truth in at least 4 of the 6 worlds, each within a wall-clock limit, and
// records episode 0 with `rosbag record` for ros_bag_test (fixture ros_e2e_bag).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "ros_graph.hpp"

namespace rftaxis::ros_test {
namespace {

constexpr int kEpisodes = 6;
constexpr int kRequiredSuccesses = 4;  // the stated fraction: two thirds
constexpr double kTimeScale = 20.0;
constexpr double kWallLimitPerEpisode_s = 60.0;  // the scenario's time budget is 600 s: 30 s at 20x

struct Outcome {
  int episode = 0;
  bool done = false, success = false;
  double error_m = NAN, sim_s = 0, wall_s = 0;
  std::string termination;
  Watch::Counts counts;
};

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

  std::vector<Outcome> outcomes;
  for (int k = 0; k < kEpisodes; ++k) {
    Outcome o;
    o.episode = k;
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
    const auto info = watch->info();
    const auto world = estimate_in_world(*watch);
    if (world && info.count("optimum_x")) {
      const Vec2 optimum(std::stod(info.at("optimum_x")), std::stod(info.at("optimum_y")));
      o.error_m = (*world - optimum).norm();
      o.success = o.done && o.error_m <= std::stod(info.at("success_radius_m"));
    }
    launch->stop(15.0);
    if (recorder) recorder->stop(15.0);
    o.counts = watch->counts();
    if (k == 0) write_published(watch->rssi_messages(), dir + "/episode0_published.csv");
    watch.reset();
    outcomes.push_back(o);
    std::printf(
        "episode %d: %s, %s, estimate error %.3f m, %.1f s simulated in %.1f s wall; messages: rssi %ld, odom %ld, "
        "cmd_vel %ld, clock %ld, ground truth %ld, status %ld\n",
        k, o.success ? "success" : "FAILURE", o.termination.c_str(), o.error_m, o.sim_s, o.wall_s, o.counts.rssi,
        o.counts.odom, o.counts.cmd_vel, o.counts.clock, o.counts.truth, o.counts.status);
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
