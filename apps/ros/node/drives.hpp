#pragma once
// The loop's Drive on a ROS base: odometry from `odom` (nav_msgs/Odometry), motion either by
// velocity commands on `cmd_vel` (CmdVelDrive: the controller of velocity_control.hpp, ticked by
// the node's control timer) or by goals to the `move_base` action (MoveBaseDrive). Both block the
// loop's thread until the command is over, wait (zero twist / goal cancelled) while the inputs
// are stale, clip a move longer than the step guard (~max_move_m), and throw Interrupted when the
// node shuts down.
#include <actionlib/client/simple_action_client.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "odometry_track.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "robot_clock.hpp"
#include "velocity_control.hpp"

namespace rftaxis::ros_adapter {

/// The `odom` subscription: an OdometryTrack behind a mutex, with the receipt time of the last pose.
class OdometryInput {
 public:
  OdometryInput(OdometryLimits limits, const RobotClock& clock) : track_(limits), clock_(clock) {}
  /// The subscriber's callback (an unstamped message takes its receipt time).
  void on_message(const nav_msgs::Odometry& msg);
  bool any() const;
  Pose2 pose() const;
  /// The stamp of pose() (robot time; 0 before the first).
  double pose_time_s() const;
  Vec2 position_at(double time_s) const;
  Vec2 to_raw(const Vec2& loop) const;
  double last_rx_s() const;
  /// The frame_id of the last message ("odom" until one arrives).
  std::string frame_id() const;
  OdometryCounts counts() const;

 private:
  mutable std::mutex mutex_;
  OdometryTrack track_;
  const RobotClock& clock_;
  double last_rx_s_ = -1e300;
  std::string frame_id_ = "odom";
};

struct DriveSettings {
  ControlLimits control;
  double control_period_s = 0.05;
  double max_move_m = 4.0;      ///< step guard: longer moves are clipped to it
  double odom_timeout_s = 0.5;  ///< no odometry for this long: stale
  double rssi_timeout_s = 1.0;  ///< no accepted RSSI for this long: stale
  double move_base_timeout_s = 60.0;
  std::string move_base_action = "move_base";
};

/// Counters for ~status.
struct DriveCounts {
  std::uint64_t moves = 0, holds = 0, blocked = 0, clipped = 0, stale_waits = 0, commands_published = 0;
  double longest_move_m = 0.0;  ///< longest commanded move (after clipping)
};

/// Freshness of the inputs on the robot's clock: odometry and RSSI receipts.
class InputGate {
 public:
  InputGate(const OdometryInput& odom, std::function<double()> last_rssi_rx_s, double odom_timeout_s,
            double rssi_timeout_s)
      : odom_(odom),
        last_rssi_(std::move(last_rssi_rx_s)),
        odom_timeout_s_(odom_timeout_s),
        rssi_timeout_s_(rssi_timeout_s) {}
  bool odom_fresh(double now_s) const { return now_s - odom_.last_rx_s() <= odom_timeout_s_; }
  /// True when no RSSI gate is set (a monitor interface is polled, not pushed).
  bool rssi_fresh(double now_s) const { return !last_rssi_ || now_s - last_rssi_() <= rssi_timeout_s_; }
  bool fresh(double now_s) const { return odom_fresh(now_s) && rssi_fresh(now_s); }

 private:
  const OdometryInput& odom_;
  std::function<double()> last_rssi_;
  double odom_timeout_s_, rssi_timeout_s_;
};

/// Common checks and counts of both drives.
class RosDriveBase : public robot::Drive {
 public:
  RosDriveBase(const DriveSettings& settings, OdometryInput& odom, const InputGate& gate, const RobotClock& clock,
               const std::atomic<bool>& stop)
      : settings_(settings), odom_(odom), gate_(gate), clock_(clock), stop_(stop) {}
  double now_s() const override { return clock_.now_s(); }
  VecN odometry_at(double time_s) const override { return VecN(odom_.position_at(time_s)); }
  VecN odometry() const override { return VecN(odom_.pose().position()); }
  int dimensions() const override { return 2; }
  DriveCounts counts() const;
  /// "idle", "moving", "holding", "waiting", "stopped".
  virtual std::string state() const = 0;

 protected:
  /// Checks a move (throws rftaxis::Error when not finite or not 2D) and clips it to the guard.
  Vec2 guarded(const VecN& displacement_m);
  void check_stop() const {
    if (stop_) throw Interrupted();
  }

  DriveSettings settings_;
  OdometryInput& odom_;
  const InputGate& gate_;
  const RobotClock& clock_;
  const std::atomic<bool>& stop_;
  mutable std::mutex mutex_;
  DriveCounts counts_;
};

class CmdVelDrive final : public RosDriveBase {
 public:
  CmdVelDrive(const DriveSettings& settings, OdometryInput& odom, const InputGate& gate, const RobotClock& clock,
              const std::atomic<bool>& stop, ros::Publisher cmd_vel);

  robot::MoveResult move_by(const VecN& displacement_m) override;
  void hold(double duration_s) override;
  std::string state() const override;

  /// One control period (the node's timer): publishes the twist, completes commands.
  void control_tick();
  /// Ends the command in progress and publishes a zero twist; later ticks publish zero too.
  void halt();

 private:
  void wait_until_done(std::unique_lock<std::mutex>& lock);
  void publish(const Twist2& t);

  CommandExecutor executor_;
  ros::Publisher cmd_vel_;
  std::condition_variable done_;
  bool halted_ = false;
};

class MoveBaseDrive final : public RosDriveBase {
 public:
  /// Waits for the action server (logging every 5 s) until it answers or the node stops.
  MoveBaseDrive(const DriveSettings& settings, OdometryInput& odom, const InputGate& gate, const RobotClock& clock,
                const std::atomic<bool>& stop);

  robot::MoveResult move_by(const VecN& displacement_m) override;
  void hold(double duration_s) override;
  std::string state() const override;
  /// Cancels a goal in progress.
  void halt();

 private:
  void wait_fresh();
  actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction> client_;
  std::atomic<int> state_{0};  // 0 idle, 1 moving, 2 holding, 3 waiting, 4 stopped
};

}  // namespace rftaxis::ros_adapter
