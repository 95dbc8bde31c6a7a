// ~drive: move_base on a real rosmaster: rftaxis_ros runs FDSA (tests/ros/data/office_fdsa.yaml)
// and sends every move as a goal to a move_base action server, which this test provides: it drives
// the fake robot (holonomic here) to each goal with cmd_vel and reports success. Asserts that every
// move went out as one goal in the odometry frame, that each was reached, and that the loop ran its
// iterations to the end with an estimate.
#include <actionlib/server/simple_action_server.h>
#include <gtest/gtest.h>
#include <move_base_msgs/MoveBaseAction.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "ros_graph.hpp"

namespace rftaxis::ros_test {
namespace {

TEST(RosMoveBase, EveryMoveIsAGoalReachedThroughTheActionServer) {
  const std::string dir = RFTAXIS_ROS_TEST_DIR "/move_base";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Master master(dir);
  if (!init_test_node("rftaxis_move_base_test")) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(3);
  spinner.start();
  Watch watch(nh);
  ros::Publisher cmd_vel = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  std::atomic<int> goals{0}, reached{0};
  std::atomic<bool> frames_ok{true};
  double worst_miss_m = 0.0;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> server(
      nh, "move_base",
      [&](const move_base_msgs::MoveBaseGoalConstPtr& goal) {
        ++goals;
        if (goal->target_pose.header.frame_id != "odom") frames_ok = false;
        const Vec2 target(goal->target_pose.pose.position.x, goal->target_pose.pose.position.y);
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (std::chrono::steady_clock::now() < until) {
          if (server.isPreemptRequested() || !ros::ok()) {
            cmd_vel.publish(geometry_msgs::Twist());
            server.setPreempted();
            return;
          }
          const auto odom = watch.latest_odometry();
          if (odom) {
            const Vec2 e = target - odom->p;
            geometry_msgs::Twist t;
            if (e.norm() < 0.03) {
              cmd_vel.publish(t);
              worst_miss_m = std::max(worst_miss_m, e.norm());
              ++reached;
              server.setSucceeded();
              return;
            }
            const Vec2 v = e / e.norm() * std::min(0.8, e.norm() / 0.1);  // the base's yaw stays 0
            t.linear.x = v.x();
            t.linear.y = v.y();
            cmd_vel.publish(t);
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        cmd_vel.publish(geometry_msgs::Twist());
        server.setAborted();
      },
      false);
  server.start();
  auto launch =
      launch_fake_robot({"scenario:=" RFTAXIS_SOURCE_DIR "/tests/ros/data/office_fdsa.yaml", "drive:=move_base",
                         "holonomic:=true", "time_scale:=5", "lockstep_s:=0", "wait_for_subscribers:=2"},
                        dir + "/launch.log");
  ASSERT_TRUE(watch.wait_for([&] { return watch.done(); }, 150.0)) << "the episode did not end: " << watch.status();
  watch.wait_for([&] { return !watch.status_field("termination").empty(); }, 5.0);
  std::printf("%s\n%d goals, %d reached\n", watch.status().c_str(), goals.load(), reached.load());
  EXPECT_EQ(watch.status_field("termination"), "iteration limit reached") << watch.status();
  EXPECT_GE(watch.status_number("iteration"), 1.0);  // the last iterate reported (a held step reports none)
  EXPECT_TRUE(frames_ok.load());
  EXPECT_GT(goals.load(), 6 * 4);  // 4 probe legs and a step per iteration (some steps are held)
  EXPECT_EQ(static_cast<double>(goals.load()), watch.status_number("moves"));
  EXPECT_EQ(reached.load(), goals.load());
  EXPECT_EQ(watch.status_number("blocked"), 0.0);
  EXPECT_TRUE(watch.estimate());
  launch->stop(15.0);
  spinner.stop();
  ros::shutdown();
}

}  // namespace
}  // namespace rftaxis::ros_test
