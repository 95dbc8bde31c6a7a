// rftaxis_ros started on its own against a real rosmaster: a bad parameter, a capture interface
// that cannot be opened, and SIGINT while it waits for its inputs. Each ends the node with its
// exit status (2: configuration, 0: stopped), a message naming the cause, and a zero twist.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ros_graph.hpp"

namespace rftaxis::ros_test {
namespace {

const std::string kNode = RFTAXIS_ROS_DEVEL "/lib/rftaxis_ros/rftaxis_ros";
const std::string kFakeRobot = RFTAXIS_ROS_DEVEL "/lib/rftaxis_ros/rftaxis_fake_robot";
const std::string kOffice = RFTAXIS_SOURCE_DIR "/examples/ros/office.yaml";

std::string read(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct NodeRun {
  int status = -100;
  long zero_twists = 0, twists = 0;
  std::string log;
};

// Runs rftaxis_ros (or `binary`) with `params` ("_name:=value"); `interrupt_after_s` > 0 sends SIGINT then.
NodeRun run_node(const std::string& name, const std::vector<std::string>& params, double interrupt_after_s = 0,
                 const std::string& binary = kNode) {
  const std::string dir = RFTAXIS_ROS_TEST_DIR "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  NodeRun r;
  Master master(dir);
  if (!init_test_node("rftaxis_node_test", false)) return r;  // wall time: no /clock here
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  std::atomic<long> zero{0}, all{0};
  ros::Subscriber sub =
      nh.subscribe<geometry_msgs::Twist>("cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& t) {
        ++all;
        if (t->linear.x == 0 && t->linear.y == 0 && t->angular.z == 0) ++zero;
      });
  std::vector<std::string> argv{binary};
  argv.insert(argv.end(), params.begin(), params.end());
  Child node(argv, dir + "/node.log");
  // The subscription must be connected before the node publishes its last zero twist.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (sub.getNumPublishers() == 0 && node.running() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (interrupt_after_s > 0) {
    std::this_thread::sleep_for(std::chrono::duration<double>(interrupt_after_s));
    r.status = node.stop(10.0);
  } else {
    while (node.running() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    r.status = node.stop(1.0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  r.zero_twists = zero;
  r.twists = all;
  r.log = read(dir + "/node.log");
  spinner.stop();
  ros::shutdown();
  return r;
}

TEST(RosNode, ABadParameterIsNamedAndTheNodeExitsWithAZeroTwist) {
  const NodeRun r =
      run_node("bad_parameter", {"_scenario:=" + kOffice, "_target_macs:=02:00:00:00:00:00", "_max_speed_mps:=-1"});
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("~max_speed_mps: must be > 0, got -1"), std::string::npos) << r.log;
  EXPECT_GE(r.zero_twists, 1);
  EXPECT_EQ(r.zero_twists, r.twists);
}

// Issue 26: nh.param used the default for a parameter of the wrong type, without a word (roscpp makes
// `_max_speed_mps:=fast` a string).
TEST(RosNode, AParameterOfTheWrongTypeIsNamedAndTheNodeExitsWithAZeroTwist) {
  const NodeRun r =
      run_node("wrong_type", {"_scenario:=" + kOffice, "_target_macs:=02:00:00:00:00:00", "_max_speed_mps:=fast"});
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("~max_speed_mps: must be a number, got a string 'fast'"), std::string::npos) << r.log;
  EXPECT_GE(r.zero_twists, 1);
  EXPECT_EQ(r.zero_twists, r.twists);
}

TEST(RosNode, TheFakeRobotNamesAParameterOfTheWrongType) {
  const NodeRun r = run_node("fake_wrong_type", {"_scenario:=" + kOffice, "_time_scale:=fast"}, 0, kFakeRobot);
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("~time_scale: must be a number, got a string 'fast'"), std::string::npos) << r.log;
}

TEST(RosNode, AnUnknownNodeInTargetMacsIsNamed) {
  const NodeRun r =
      run_node("bad_macs", {"_scenario:=" + kOffice, "_target_macs:=02:00:00:00:00:00,02:00:00:00:00:01"});
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("~target_macs"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("the scenario has 1 node(s)"), std::string::npos) << r.log;
}

TEST(RosNode, ACaptureInterfaceThatCannotBeOpenedIsAnError) {
  const NodeRun r = run_node(
      "bad_interface", {"_scenario:=" + kOffice, "_target_macs:=02:00:00:00:00:00", "_interface:=no-such-interface0"});
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 2) << r.log;
  EXPECT_NE(r.log.find("no-such-interface0"), std::string::npos) << r.log;
  EXPECT_GE(r.zero_twists, 1);
}

TEST(RosNode, SigintWhileWaitingForInputsEndsItCleanlyWithAZeroTwist) {
  const NodeRun r = run_node("sigint", {"_scenario:=" + kOffice, "_target_macs:=02:00:00:00:00:00"}, 1.0);
  if (r.status == -100) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  EXPECT_EQ(r.status, 0) << r.log;
  EXPECT_GE(r.zero_twists, 1);
  EXPECT_EQ(r.zero_twists, r.twists);
}

}  // namespace
}  // namespace rftaxis::ros_test
