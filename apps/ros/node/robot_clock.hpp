#pragma once
// The robot's clock for the loop: ROS time (the simulated /clock under /use_sim_time) since the
// instant the node's time became valid. Message stamps map onto it exactly (ros::Time arithmetic).
#include <ros/time.h>

#include <atomic>
#include <stdexcept>

namespace rftaxis::ros_adapter {

class RobotClock {
 public:
  explicit RobotClock(const ros::Time& origin) : origin_(origin) {}
  const ros::Time& origin() const { return origin_; }
  double to_robot_s(const ros::Time& stamp) const { return (stamp - origin_).toSec(); }
  ros::Time to_ros(double robot_s) const { return origin_ + ros::Duration(robot_s); }
  double now_s() const { return to_robot_s(ros::Time::now()); }

 private:
  ros::Time origin_;
};

/// Thrown out of a Drive or RssiSource call when the node is shutting down (SIGINT, SIGTERM): it
/// unwinds the loop, and main publishes the zero command.
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace rftaxis::ros_adapter
