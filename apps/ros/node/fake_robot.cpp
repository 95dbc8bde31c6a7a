// rftaxis_fake_robot: the project's simulated robot and radio behind ROS topics, for running
// rftaxis_ros (or anything else) with no robot (docs/ros.md, "The fake robot").
//
// A base that integrates `cmd_vel` (differential: linear.x and angular.z; holonomic: linear.y
// too), clipped to the scenario's robot.speed_mps and ~max_turn_rate_radps, in steps of ~step_s
// of simulated time; every step moves robot::SimulatedRobot (motor noise, walls and bounds stop
// it) and hears its packets. It publishes `odom` (nav_msgs/Odometry: the robot's own drifting
// odometry, zero at the start, heading exact), `rssi` (wifi_sensor/RssiMulti: one entry per
// packet, stamped at its arrival, as soon as the step that heard it ends), and, where rftaxis_ros
// never looks, `~ground_truth` (nav_msgs/Odometry in the world frame `map`), `~optimum`
// (geometry_msgs/PointStamped, latched) and `~info` (std_msgs/String, latched). Under /use_sim_time
// it publishes /clock, ~time_scale times faster than the wall clock.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>
#include <wifi_sensor/RssiMulti.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "fake_world.hpp"
#include "node_params.hpp"
#include "rftaxis/core/error.hpp"
#include "taxis_bridge.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using namespace rftaxis;

struct FakeConfig {
  std::string scenario;
  std::uint64_t seed = 0, episode = 0;  // 64 bits: ~seed may be a string of digits (node_params.hpp)
  double time_scale = 1.0, step_s = 0.02, max_turn_rate_radps = 2.0, cmd_timeout_s = 0.5;
  double start_time_s = 1000.0, start_yaw = 0.0, duration_s = 0.0;
  double lockstep_s = 0.0, lockstep_wait_s = 1.0;
  bool holonomic = false;
  int wait_for_subscribers = 1;
  std::vector<std::string> node_macs;  // index = node
  std::string my_mac = "02:00:00:00:01:00";
  std::string odom_frame = "odom", base_frame = "base_link", world_frame = "map";
};

[[noreturn]] void fail(const std::string& key, const std::string& reason) {
  throw ConfigError("rftaxis_fake_robot", 0, key, reason);
}

FakeConfig read_config(const ros::NodeHandle& nh, std::size_t nodes) {
  FakeConfig c;
  const ros_adapter::ParamReader p(nh, "rftaxis_fake_robot");
  c.scenario = p.text("scenario", "");
  if (c.scenario.empty()) fail("~scenario", "required: a scenario YAML");
  c.seed = p.uint64("seed", 0);
  c.episode = p.uint64("episode", 0);
  c.time_scale = p.positive("time_scale", 1.0);
  c.step_s = p.positive("step_s", 0.02);
  c.max_turn_rate_radps = p.positive("max_turn_rate_radps", 2.0);
  c.cmd_timeout_s = p.positive("cmd_timeout_s", 0.5);
  c.start_time_s = p.positive("start_time_s", 1000.0);
  c.start_yaw = p.number("start_yaw", 0.0);
  c.duration_s = p.non_negative("duration_s", 0.0);
  c.lockstep_s = p.non_negative("lockstep_s", 0.0);
  c.lockstep_wait_s = p.positive("lockstep_wait_s", 1.0);
  c.holonomic = p.flag("holonomic", false);
  c.wait_for_subscribers = p.integer("wait_for_subscribers", 1, 0);
  c.my_mac = p.text("my_mac", c.my_mac);
  c.odom_frame = p.text("odom_frame", c.odom_frame);
  c.base_frame = p.text("base_frame", c.base_frame);
  c.world_frame = p.text("world_frame", c.world_frame);
  XmlRpc::XmlRpcValue macs;
  if (nh.getParam("node_macs", macs)) {
    if (macs.getType() != XmlRpc::XmlRpcValue::TypeArray)
      fail("~node_macs", "must be a list of MACs (the i-th is node i)");
    for (int i = 0; i < macs.size(); ++i) {
      if (macs[i].getType() != XmlRpc::XmlRpcValue::TypeString) fail("~node_macs", "must be a list of strings");
      c.node_macs.push_back(static_cast<std::string>(macs[i]));
    }
  }
  if (c.node_macs.size() > nodes) fail("~node_macs", "more MACs than the scenario has nodes");
  for (std::size_t i = c.node_macs.size(); i < nodes; ++i) {
    char mac[18];
    std::snprintf(mac, sizeof mac, "02:00:00:00:00:%02x", static_cast<unsigned>(i & 0xffU));
    c.node_macs.emplace_back(mac);
  }
  return c;
}

void set_yaw(geometry_msgs::Quaternion& q, double yaw) {
  q.x = q.y = 0.0;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
}

struct Command {
  std::mutex mutex;
  geometry_msgs::Twist twist;
  double received_s = -1e300;  // simulated time
  std::atomic<double> now_s{0.0};
  long count = 0;
  void on_message(const geometry_msgs::Twist& t) {
    std::lock_guard<std::mutex> lock(mutex);
    twist = t;
    received_s = now_s.load();
    ++count;
  }
};

// Lockstep (~lockstep_s > 0): once commands flow, simulated time never runs more than lockstep_s
// past the last cmd_vel, so a controller starved of CPU sees the same simulation, only slower. A
// controller that stops commanding (done, gone) releases the clock after lockstep_wait_s of wall time.
void wait_for_commands(Command& command, double t, const FakeConfig& c, long& waits,
                       std::chrono::steady_clock::time_point& wall_start) {
  auto behind = [&] {
    std::lock_guard<std::mutex> lock(command.mutex);
    return command.count > 0 && t - command.received_s > c.lockstep_s;
  };
  if (!behind()) return;
  ++waits;
  const auto from = std::chrono::steady_clock::now();
  const auto until = from + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(c.lockstep_wait_s));
  while (behind() && !g_stop && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  wall_start += std::chrono::steady_clock::now() - from;  // the wait does not count against the pace
  std::lock_guard<std::mutex> lock(command.mutex);
  if (t - command.received_s > c.lockstep_s) command.received_s = t;  // released: go on without commands
}

int run(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
  std::unique_ptr<ros_bridge::FakeWorld> world;
  FakeConfig c;
  try {
    const ros_adapter::ParamReader p(pnh, "rftaxis_fake_robot");
    const std::string scenario = p.text("scenario", "");
    if (scenario.empty()) fail("~scenario", "required: a scenario YAML");
    world = std::make_unique<ros_bridge::FakeWorld>(scenario, p.uint64("seed", 0), p.uint64("episode", 0));
    c = read_config(pnh, world->info().node_names.size());
  } catch (const Error& e) {
    ROS_FATAL("%s", e.what());
    return 2;
  }
  const ros_bridge::FakeWorldInfo& info = world->info();
  bool sim_time = false;
  ros::param::param("/use_sim_time", sim_time, false);
  if (!sim_time && c.time_scale != 1.0) {
    ROS_WARN("~time_scale %.3g ignored: /use_sim_time is not set, so the fake robot runs on the wall clock",
             c.time_scale);
    c.time_scale = 1.0;
  }

  ros::Publisher clock_pub;
  if (sim_time) clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Publisher odom_pub = nh.advertise<nav_msgs::Odometry>("odom", 50);
  ros::Publisher rssi_pub = nh.advertise<wifi_sensor::RssiMulti>("rssi", 200);
  ros::Publisher truth_pub = pnh.advertise<nav_msgs::Odometry>("ground_truth", 50);
  ros::Publisher optimum_pub = pnh.advertise<geometry_msgs::PointStamped>("optimum", 1, true);
  ros::Publisher info_pub = pnh.advertise<std_msgs::String>("info", 1, true);
  Command command;
  ros::Subscriber cmd_sub =
      nh.subscribe("cmd_vel", 10, &Command::on_message, &command, ros::TransportHints().tcpNoDelay());
  ros::AsyncSpinner spinner(1);
  spinner.start();

  // Simulated time = origin + world clock; on the wall clock the origin is now.
  const ros::Time origin = sim_time ? ros::Time(c.start_time_s) : ros::Time::now();
  auto stamp = [&](double t) { return origin + ros::Duration(t); };
  {
    geometry_msgs::PointStamped p;
    p.header.frame_id = c.world_frame;
    p.header.stamp = origin;
    p.point.x = info.optimum.x();
    p.point.y = info.optimum.y();
    optimum_pub.publish(p);
    std::ostringstream o;
    o.precision(17);
    o << "scenario=" << c.scenario << " seed=" << info.seed << " episode=" << info.episode
      << " start_x=" << info.start.x() << " start_y=" << info.start.y() << " start_yaw=" << c.start_yaw
      << " optimum_x=" << info.optimum.x() << " optimum_y=" << info.optimum.y()
      << " success_radius_m=" << info.success_radius_m << " speed_mps=" << info.speed_mps
      << " packet_rate_hz=" << info.packet_rate_hz;
    for (std::size_t i = 0; i < info.node_names.size(); ++i)
      o << " node" << i << "=" << info.node_names[i] << "@" << c.node_macs[i];
    std_msgs::String s;
    s.data = o.str();
    info_pub.publish(s);
    ROS_INFO("%s", s.data.c_str());
  }

  double yaw = c.start_yaw;
  auto publish_clock = [&](double t) {
    if (!sim_time) return;
    rosgraph_msgs::Clock clock;
    clock.clock = stamp(t);
    clock_pub.publish(clock);
  };
  auto publish_state = [&](double t) {
    const Vec2 odo = world->odometry();
    nav_msgs::Odometry odom;
    odom.header.stamp = stamp(t);
    odom.header.frame_id = c.odom_frame;
    odom.child_frame_id = c.base_frame;
    odom.pose.pose.position.x = odo.x();
    odom.pose.pose.position.y = odo.y();
    set_yaw(odom.pose.pose.orientation, yaw);
    {
      std::lock_guard<std::mutex> lock(command.mutex);
      odom.twist.twist = command.twist;
    }
    odom_pub.publish(odom);
    const ros_bridge::FakeWorldTruth truth = world->truth();
    nav_msgs::Odometry gt = odom;
    gt.header.frame_id = c.world_frame;
    gt.pose.pose.position.x = truth.position.x();
    gt.pose.pose.position.y = truth.position.y();
    truth_pub.publish(gt);
    publish_clock(t);
  };

  // Start when the listeners are there: ~wait_for_subscribers on rssi, and a cmd_vel publisher.
  auto last_log = std::chrono::steady_clock::now();
  while (!g_stop && ros::ok() &&
         (static_cast<int>(rssi_pub.getNumSubscribers()) < c.wait_for_subscribers || cmd_sub.getNumPublishers() < 1)) {
    publish_clock(0.0);  // the clock stands at the origin, so nodes see a valid time
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (std::chrono::steady_clock::now() - last_log > std::chrono::seconds(5)) {
      ROS_INFO("waiting for %d subscriber(s) of rssi (%u) and a publisher of cmd_vel (%u)", c.wait_for_subscribers,
               rssi_pub.getNumSubscribers(), cmd_sub.getNumPublishers());
      last_log = std::chrono::steady_clock::now();
    }
  }
  ROS_INFO("running: step %.3f s, %.2fx the wall clock", c.step_s, c.time_scale);

  std::vector<robot::RssiReading> heard;
  // Wall instant of simulated time 0; moved on when the process falls behind (a busy machine), so
  // that the simulation slows down rather than racing to catch up.
  auto wall_start = std::chrono::steady_clock::now();
  long steps = 0, rssi_messages = 0;
  long lockstep_waits = 0;
  while (!g_stop && ros::ok()) {
    const double t = world->now_s();
    if (c.duration_s > 0 && t >= c.duration_s) break;
    if (c.lockstep_s > 0.0) wait_for_commands(command, t, c, lockstep_waits, wall_start);
    geometry_msgs::Twist twist;
    {
      std::lock_guard<std::mutex> lock(command.mutex);
      if (t - command.received_s <= c.cmd_timeout_s) twist = command.twist;  // a base stops without commands
    }
    const double wz = std::clamp(twist.angular.z, -c.max_turn_rate_radps, c.max_turn_rate_radps);
    const double vy = c.holonomic ? twist.linear.y : 0.0;
    const double mid = yaw + 0.5 * wz * c.step_s;
    const Vec2 d = c.step_s * Vec2(std::cos(mid) * twist.linear.x - std::sin(mid) * vy,
                                   std::sin(mid) * twist.linear.x + std::cos(mid) * vy);
    if (std::isfinite(d.x()) && std::isfinite(d.y()) && std::isfinite(wz)) {
      world->step(d, c.step_s);
      yaw = std::remainder(yaw + wz * c.step_s, 2.0 * M_PI);
    } else {
      world->step(Vec2::Zero(), c.step_s);
    }
    const double now = world->now_s();
    command.now_s = now;
    heard.clear();
    world->poll(now, heard);
    if (!heard.empty()) {
      wifi_sensor::RssiMulti msg;
      msg.header.stamp = stamp(now);
      for (const auto& r : heard) {
        wifi_sensor::Rssi e;
        e.header.stamp = stamp(r.time_s);
        e.my_mac_addr = c.my_mac;
        e.their_mac_addr = c.node_macs[r.node];
        e.rssi.push_back(static_cast<float>(r.rssi_dbm));
        msg.data.push_back(e);
      }
      rssi_pub.publish(msg);
      ++rssi_messages;
    }
    publish_state(now);
    ++steps;
    const auto due = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(now / c.time_scale));
    const auto wall_now = std::chrono::steady_clock::now();
    if (wall_now > due + std::chrono::milliseconds(50)) wall_start += wall_now - due;
    std::this_thread::sleep_until(due);
  }
  const ros_bridge::FakeWorldTruth truth = world->truth();
  ROS_INFO(
      "stopped at %.2f s: %ld steps, %ld rssi messages, %ld packets heard of %ld sent, path %.2f m, %ld cmd_vel, "
      "%ld lockstep waits",
      world->now_s(), steps, rssi_messages, truth.packets_received, truth.packets_sent, truth.path_length_m,
      command.count, lockstep_waits);
  spinner.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "rftaxis_fake_robot", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const int rc = run(nh, pnh);
  ros::shutdown();
  return rc;
}
