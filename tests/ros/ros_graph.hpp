#pragma once
// Test harness for the ROS graph tests: child processes, a rosmaster on a free loopback port, the
// fake robot + rftaxis_ros started with roslaunch (fake_robot.launch), and a watcher node in the
// test process that counts what is exchanged and keeps what the assertions need. One ROS test
// per process (ros::init runs once): ctest runs each discovered test in its own process.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <sys/types.h>
#include <wifi_sensor/RssiMulti.h>

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::ros_test {

/// A child process in its own process group, stdout and stderr to `log`; stopped when destroyed.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  /// SIGINT, then SIGTERM and SIGKILL after grace_s each; returns the exit status (or -signal).
  int stop(double grace_s = 10.0);
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

/// A rosmaster on a free port of 127.0.0.1; this process's ROS environment (ROS_MASTER_URI,
/// ROS_IP, ROS_LOG_DIR, ROS_HOME, ROS_PACKAGE_PATH) points at it and at the build's ROS tree.
class Master {
 public:
  explicit Master(const std::string& work_dir);
  const std::string& uri() const { return uri_; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, uri_;
  std::unique_ptr<Child> process_;
};

/// ros::init once for this process (wall time for the test node itself), then sets /use_sim_time
/// (to `sim_time`) for the nodes it starts. False when ROS was already initialised in this process.
bool init_test_node(const std::string& name, bool sim_time = true);

struct Stamped2 {
  double t = 0.0;  ///< message stamp [s]
  Vec2 p = Vec2::Zero();
};

/// What the test node sees of the graph (all counts since construction).
class Watch {
 public:
  /// `relay`: publish `rssi` and `odom` from the fake robot's `fake/rssi` and `fake/odom`, through
  /// the two hooks (they may change, drop (return false) or add messages); the relay subscribes to
  /// the fake topics only once rftaxis_ros listens to its own, so the clock starts with the node up.
  struct Relay {
    std::function<bool(wifi_sensor::RssiMulti&, double sim_now, ros::Publisher& out)> rssi;
    std::function<bool(nav_msgs::Odometry&, double sim_now)> odom;
  };
  explicit Watch(ros::NodeHandle& nh, std::optional<Relay> relay = std::nullopt);
  ~Watch();

  double sim_now() const { return sim_now_.load(); }
  bool done() const { return done_.load(); }
  std::string status() const;
  /// Value of `key` in the latest status ("" when absent).
  std::string status_field(const std::string& key) const;
  double status_number(const std::string& key) const;
  /// Statuses with the simulated time they arrived at.
  std::vector<std::pair<double, std::string>> statuses() const;
  std::optional<Vec2> estimate() const;
  /// The fake robot's ~info, parsed (key -> value).
  std::map<std::string, std::string> info() const;
  /// Ground truth at the latest stamp the odometry was also seen at: (truth, odometry).
  std::optional<std::pair<Vec2, Vec2>> truth_and_odometry() const;
  /// The latest odometry seen (stamp, position); nullopt before the first.
  std::optional<Stamped2> latest_odometry() const;
  /// The true path (stamp, world position), every step.
  std::vector<Stamped2> truth_path() const;
  /// cmd_vel messages with the simulated time they arrived at: (t, vx, vy, wz).
  struct Command {
    double t, vx, vy, wz;
  };
  std::vector<Command> commands() const;
  /// The rssi messages rftaxis_ros was sent (after the relay, if any).
  std::vector<wifi_sensor::RssiMulti> rssi_messages() const;
  struct Counts {
    long clock = 0, odom = 0, rssi = 0, cmd_vel = 0, truth = 0, status = 0;
  };
  Counts counts() const;
  /// Waits (wall clock) until `predicate` or `wall_s` passes; true when it held.
  bool wait_for(const std::function<bool()>& predicate, double wall_s) const;

 private:
  void on_rssi_out(const wifi_sensor::RssiMulti& m);
  ros::NodeHandle& nh_;
  std::optional<Relay> relay_;
  mutable std::mutex mutex_;
  std::atomic<double> sim_now_{0.0};
  std::atomic<bool> done_{false};
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber fake_rssi_, fake_odom_;
  ros::Publisher rssi_pub_, odom_pub_;
  ros::Timer relay_timer_;
  std::string status_;
  std::vector<std::pair<double, std::string>> statuses_;
  std::optional<Vec2> estimate_;
  std::string info_;
  std::deque<Stamped2> odom_recent_, truth_recent_;
  std::vector<Stamped2> truth_path_;
  std::vector<Command> commands_;
  std::vector<wifi_sensor::RssiMulti> rssi_;
  Counts counts_;
};

/// roslaunch of fake_robot.launch with these arguments ("name:=value"), output to `log`.
std::unique_ptr<Child> launch_fake_robot(const std::vector<std::string>& args, const std::string& log);

/// The world position of an estimate made in the odometry frame: truth + (estimate - odometry),
/// at the latest step both were seen.
std::optional<Vec2> estimate_in_world(const Watch& w);

}  // namespace rftaxis::ros_test
