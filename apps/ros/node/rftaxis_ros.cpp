// rftaxis_ros: the taxis loop on a ROS 1 robot (docs/ros.md).
//
// A thin adapter over the library (STYLE.md, "Our rule for ROS nodes"): parameters are read once
// into NodeConfig and validated; the subscriber callbacks only hand messages to the inputs
// (RosRssiSource, OdometryInput); the control loop runs on its own ROS timer at ~control_rate_hz
// (CmdVelDrive::control_tick); the taxis loop (seek::run_episode, through ros_bridge::TaxisLoop)
// runs on the main thread and blocks in the Drive; every exit path publishes a zero twist.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <wifi_sensor/RssiMulti.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "drives.hpp"
#include "node_config.hpp"
#include "rftaxis/core/error.hpp"
#include "rssi_input.hpp"
#include "taxis_bridge.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using namespace rftaxis;
using namespace rftaxis::ros_adapter;

// What ~status reports: one line of key=value pairs (docs/ros.md, "~status").
struct Progress {
  std::mutex mutex;
  std::string state = "starting";
  int iteration = 0;
  long steps = 0;
  long packets = 0;
  std::string termination;
};

class Node {
 public:
  explicit Node(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {}

  int run() {
    cmd_vel_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    estimate_pub_ = pnh_.advertise<geometry_msgs::PointStamped>("estimate", 1, true);
    status_pub_ = pnh_.advertise<std_msgs::String>("status", 1, true);
    done_pub_ = pnh_.advertise<std_msgs::Bool>("done", 1, true);
    try {
      config_ = read_node_config(pnh_, loop_);
    } catch (const Error& e) {
      ROS_FATAL("%s", e.what());
      finish_zero();
      return 2;
    }
    const auto& s = loop_->settings();
    ROS_INFO("scenario %s: %s on %s (%zu node(s)), speed %.2f m/s, step guard %.2f m", s.source.c_str(),
             s.algorithm.c_str(), s.objective_nodes.empty() ? "?" : s.objective_nodes.front().c_str(),
             s.node_names.size(), config_.drive_settings.control.max_speed_mps, config_.drive_settings.max_move_m);
    int rc = 0;
    if (!wait_for_time()) {
      finish_zero();
      return 0;
    }
    clock_ = std::make_unique<RobotClock>(ros::Time::now());
    if (!build_inputs()) {
      finish_zero();
      return 2;
    }
    if (!wait_for_inputs() || !build_drive()) {
      finish_zero();
      return 0;
    }
    rc = run_loop();
    if (!config_.exit_when_done) {
      set_state("done");
      while (!g_stop && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    finish_zero();
    return rc;
  }

 private:
  bool wait_for_time() {
    set_state("waiting_for_time");
    while (!ros::Time::isValid() || ros::Time::now().isZero()) {
      if (g_stop || !ros::ok()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  bool build_inputs() {
    const auto& s = loop_->settings();
    OdometryLimits ol;
    ol.max_speed_mps = config_.drive_settings.control.max_speed_mps;
    ol.max_turn_rate_radps = config_.drive_settings.control.max_turn_rate_radps;
    ol.jump_m = config_.odom_jump_m;
    ol.jump_rad = config_.odom_jump_rad;
    odom_ = std::make_unique<OdometryInput>(ol, *clock_);
    // No Nagle: a control loop wants each message now, not batched.
    odom_sub_ = nh_.subscribe("odom", 50, &OdometryInput::on_message, odom_.get(), ros::TransportHints().tcpNoDelay());
    try {
      if (config_.interface.empty()) {
        RssiConverter converter(config_.macs, *clock_, 1.0 / s.packet_rate_hz, 1.0, config_.rssi_range);
        rssi_ = std::make_unique<RosRssiSource>(std::move(converter), *clock_, config_.rssi_grace_s, g_stop,
                                                config_.readings_log);
        rssi_sub_ =
            nh_.subscribe("rssi", 200, &RosRssiSource::on_message, rssi_.get(), ros::TransportHints().tcpNoDelay());
        gate_ = std::make_unique<InputGate>(
            *odom_, [this] { return rssi_->last_accepted_rx_s(); }, config_.drive_settings.odom_timeout_s,
            config_.drive_settings.rssi_timeout_s);
      } else {
        bool sim_time = false;
        ros::param::param("/use_sim_time", sim_time, false);
        if (sim_time)
          throw ConfigError("rftaxis_ros", 0, "~interface", "a live capture needs wall time: /use_sim_time is set");
        std::vector<std::pair<std::string, std::uint32_t>> macs(config_.macs.begin(), config_.macs.end());
        const RobotClock* clock = clock_.get();
        monitor_ = ros_bridge::open_monitor_source(config_.interface, macs, clock->origin().toSec(),
                                                   [clock] { return clock->now_s(); });
        gate_ = std::make_unique<InputGate>(*odom_, nullptr, config_.drive_settings.odom_timeout_s,
                                            config_.drive_settings.rssi_timeout_s);
      }
    } catch (const Error& e) {
      ROS_FATAL("%s", e.what());
      return false;
    }
    return true;
  }

  bool wait_for_inputs() {
    set_state("waiting_for_inputs");
    auto last_log = std::chrono::steady_clock::now();
    while (!(odom_->any() && (rssi_ == nullptr || rssi_->last_accepted_rx_s() > -1e300))) {
      if (g_stop || !ros::ok()) return false;
      if (std::chrono::steady_clock::now() - last_log > std::chrono::seconds(5)) {
        ROS_WARN("waiting for %s%s", odom_->any() ? "" : "odometry on odom ",
                 rssi_ == nullptr || rssi_->last_accepted_rx_s() > -1e300 ? "" : "readings of ~target_macs on rssi");
        last_log = std::chrono::steady_clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  bool build_drive() {
    set_state(config_.drive == "move_base" ? "waiting_for_move_base" : "starting");
    try {
      if (config_.drive == "move_base") {
        move_base_ = std::make_unique<MoveBaseDrive>(config_.drive_settings, *odom_, *gate_, *clock_, g_stop);
        drive_ = move_base_.get();
      } else {
        cmd_drive_ = std::make_unique<CmdVelDrive>(config_.drive_settings, *odom_, *gate_, *clock_, g_stop, cmd_vel_);
        drive_ = cmd_drive_.get();
        control_timer_ = nh_.createTimer(ros::Duration(config_.drive_settings.control_period_s),
                                         [this](const ros::TimerEvent&) { cmd_drive_->control_tick(); });
      }
    } catch (const Interrupted&) {
      return false;
    }
    status_timer_ = nh_.createTimer(ros::Duration(1.0 / config_.status_rate_hz),
                                    [this](const ros::TimerEvent&) { publish_status(); });
    return true;
  }

  int run_loop() {
    set_state("running");
    ros_bridge::LoopObserver observer;
    const bool iterates_are_estimates = loop_->settings().algorithm != "continuous";
    observer.on_iterate = [&](int k, const VecN& x) {
      {
        std::lock_guard<std::mutex> lock(progress_.mutex);
        progress_.iteration = k;
        ++progress_.steps;
      }
      if (iterates_are_estimates) publish_estimate(x.head<2>());
    };
    observer.on_reading = [&](const robot::RssiReading&, const VecN&) {
      std::lock_guard<std::mutex> lock(progress_.mutex);
      ++progress_.packets;
    };
    robot::RssiSource& source = rssi_ ? static_cast<robot::RssiSource&>(*rssi_) : *monitor_;
    int rc = 0;
    std::string termination;
    try {
      const ros_bridge::LoopReport r = loop_->run(*drive_, source, config_.seed, observer);
      halt();
      publish_estimate(r.estimate.head<2>());
      std::ostringstream t;
      t << r.termination;
      termination = t.str();
      ROS_INFO("done: %s after %d iteration(s), %ld packets, %.1f s; estimate (%.3f, %.3f) in the loop's frame",
               r.termination.c_str(), r.iterations, r.packets_used, r.time_s, r.estimate.x(), r.estimate.y());
    } catch (const Interrupted&) {
      halt();
      termination = "interrupted";
    } catch (const std::exception& e) {
      halt();
      ROS_ERROR("the loop failed: %s", e.what());
      termination = std::string("failed: ") + e.what();
      rc = 1;
    }
    {
      std::lock_guard<std::mutex> lock(progress_.mutex);
      progress_.termination = termination;
    }
    set_state(rc == 0 ? "done" : "failed");
    std_msgs::Bool done;
    done.data = true;
    done_pub_.publish(done);
    return rc;
  }

  void halt() {
    if (cmd_drive_) cmd_drive_->halt();
    if (move_base_) move_base_->halt();
  }

  void publish_estimate(const Vec2& loop_frame) {
    geometry_msgs::PointStamped p;
    p.header.stamp = ros::Time::now();
    p.header.frame_id = odom_->frame_id();
    const Vec2 raw = odom_->to_raw(loop_frame);
    p.point.x = raw.x();
    p.point.y = raw.y();
    estimate_pub_.publish(p);
  }

  void set_state(const std::string& state) {
    {
      std::lock_guard<std::mutex> lock(progress_.mutex);
      progress_.state = state;
    }
    publish_status();
  }

  void publish_status() {
    std::ostringstream o;
    {
      std::lock_guard<std::mutex> lock(progress_.mutex);
      std::string state = progress_.state;
      if (state == "running" && drive_ != nullptr) {
        const std::string d = cmd_drive_ ? cmd_drive_->state() : move_base_->state();
        state = d == "waiting" ? "waiting_for_inputs" : d;
      }
      o << "state=" << state << " t=" << (clock_ ? clock_->now_s() : 0.0) << " iteration=" << progress_.iteration
        << " steps=" << progress_.steps << " packets=" << progress_.packets;
    }
    if (rssi_) {
      const RssiCounts c = rssi_->counts();
      o << " rssi_messages=" << c.messages << " readings=" << c.accepted
        << " dropped_non_finite=" << c.dropped_non_finite << " dropped_out_of_range=" << c.dropped_out_of_range
        << " dropped_unknown_mac=" << c.dropped_unknown_mac
        << " dropped_empty=" << c.dropped_empty << " dropped_out_of_order=" << c.dropped_out_of_order
        << " dropped_bad_stamp=" << c.dropped_bad_stamp;
    }
    if (odom_) {
      const OdometryCounts c = odom_->counts();
      o << " odom_messages=" << c.accepted << " odom_jumps=" << c.jumps
        << " odom_dropped=" << c.out_of_order + c.non_finite;
    }
    if (drive_ != nullptr) {
      const DriveCounts c = cmd_drive_ ? cmd_drive_->counts() : move_base_->counts();
      o << " moves=" << c.moves << " holds=" << c.holds << " blocked=" << c.blocked << " clipped=" << c.clipped
        << " longest_move_m=" << c.longest_move_m << " stale_waits=" << c.stale_waits
        << " cmd_vel_sent=" << c.commands_published;
    }
    {
      std::lock_guard<std::mutex> lock(progress_.mutex);
      if (!progress_.termination.empty()) o << " termination=\"" << progress_.termination << "\"";
    }
    std_msgs::String msg;
    msg.data = o.str();
    status_pub_.publish(msg);
  }

  // Every exit: a zero twist (twice, a base may drop one), the timers stopped. Right after start the
  // base may not be connected yet: wait a little for it, so that the zero reaches it.
  void finish_zero() {
    control_timer_.stop();
    halt();
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    while (cmd_vel_.getNumSubscribers() == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    geometry_msgs::Twist zero;
    cmd_vel_.publish(zero);
    cmd_vel_.publish(zero);
    if (g_stop) set_state("stopped");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last messages leave
  }

  ros::NodeHandle& nh_;
  ros::NodeHandle& pnh_;
  NodeConfig config_;
  std::unique_ptr<ros_bridge::TaxisLoop> loop_;
  std::unique_ptr<RobotClock> clock_;
  std::unique_ptr<OdometryInput> odom_;
  std::unique_ptr<RosRssiSource> rssi_;
  std::unique_ptr<robot::RssiSource> monitor_;
  std::unique_ptr<InputGate> gate_;
  std::unique_ptr<CmdVelDrive> cmd_drive_;
  std::unique_ptr<MoveBaseDrive> move_base_;
  robot::Drive* drive_ = nullptr;
  ros::Publisher cmd_vel_, estimate_pub_, status_pub_, done_pub_;
  ros::Subscriber odom_sub_, rssi_sub_;
  ros::Timer control_timer_, status_timer_;
  Progress progress_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "rftaxis_ros", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  ros::AsyncSpinner spinner(3);
  spinner.start();
  int rc = 0;
  {
    Node node(nh, pnh);
    rc = node.run();
  }
  spinner.stop();
  ros::shutdown();
  return rc;
}
