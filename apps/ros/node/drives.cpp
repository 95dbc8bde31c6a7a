#include "drives.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "rftaxis/core/error.hpp"

namespace rftaxis::ros_adapter {

namespace {
double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}
}  // namespace

// ---- OdometryInput ----

void OdometryInput::on_message(const nav_msgs::Odometry& msg) {
  const ros::Time received = ros::Time::now();
  const ros::Time stamp = msg.header.stamp.isZero() ? received : msg.header.stamp;
  const Pose2 raw{msg.pose.pose.position.x, msg.pose.pose.position.y, yaw_of(msg.pose.pose.orientation)};
  std::lock_guard<std::mutex> lock(mutex_);
  const auto added = track_.add(clock_.to_robot_s(stamp), raw);
  switch (added) {
    case OdometryTrack::Added::kJump:
      ROS_WARN("odom: a jump to (%.3f, %.3f, yaw %.3f) the base cannot have driven: removed (re-based, %lu so far)",
               raw.x, raw.y, raw.yaw, static_cast<unsigned long>(track_.counts().jumps));
      break;
    case OdometryTrack::Added::kOutOfOrder:
      ROS_WARN_THROTTLE(5.0, "odom: dropped a pose stamped at or before the last (%lu so far)",
                        static_cast<unsigned long>(track_.counts().out_of_order));
      return;
    case OdometryTrack::Added::kNonFinite:
      ROS_WARN_THROTTLE(5.0, "odom: dropped a non-finite pose (%lu so far)",
                        static_cast<unsigned long>(track_.counts().non_finite));
      return;
    case OdometryTrack::Added::kAccepted:
      break;
  }
  last_rx_s_ = clock_.to_robot_s(received);
  if (!msg.header.frame_id.empty()) frame_id_ = msg.header.frame_id;
}

bool OdometryInput::any() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !track_.empty();
}
Pose2 OdometryInput::pose() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return track_.latest();
}
double OdometryInput::pose_time_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return track_.latest_time_s();
}
Vec2 OdometryInput::position_at(double time_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return track_.position_at(time_s);
}
Vec2 OdometryInput::to_raw(const Vec2& loop) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return track_.to_raw(loop);
}
double OdometryInput::last_rx_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_rx_s_;
}
std::string OdometryInput::frame_id() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frame_id_;
}
OdometryCounts OdometryInput::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return track_.counts();
}

// ---- RosDriveBase ----

DriveCounts RosDriveBase::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

Vec2 RosDriveBase::guarded(const VecN& displacement_m) {
  if (displacement_m.size() != 2)
    throw Error("rftaxis_ros: move_by: the base moves in 2D, got a move of dimension " +
                std::to_string(displacement_m.size()));
  Vec2 d = displacement_m.head<2>();
  if (!d.allFinite()) throw Error("rftaxis_ros: move_by: the displacement is not finite");
  const double length = d.norm();
  std::lock_guard<std::mutex> lock(mutex_);
  if (length > settings_.max_move_m) {
    ROS_WARN("move of %.3f m is longer than the step guard ~max_move_m = %.3f m: clipped", length,
             settings_.max_move_m);
    d *= settings_.max_move_m / length;
    ++counts_.clipped;
  }
  ++counts_.moves;
  counts_.longest_move_m = std::max(counts_.longest_move_m, d.norm());
  return d;
}

// ---- CmdVelDrive ----

CmdVelDrive::CmdVelDrive(const DriveSettings& settings, OdometryInput& odom, const InputGate& gate,
                         const RobotClock& clock, const std::atomic<bool>& stop, ros::Publisher cmd_vel)
    : RosDriveBase(settings, odom, gate, clock, stop),
      executor_(settings.control, settings.control_period_s),
      cmd_vel_(std::move(cmd_vel)) {}

void CmdVelDrive::wait_until_done(std::unique_lock<std::mutex>& lock) {
  while (executor_.busy()) {
    if (stop_ || halted_) throw Interrupted();
    done_.wait_for(lock, std::chrono::milliseconds(20));
  }
}

robot::MoveResult CmdVelDrive::move_by(const VecN& displacement_m) {
  const Vec2 d = guarded(displacement_m);
  check_stop();
  const Pose2 start = odom_.pose();
  robot::MoveResult result{VecN::Zero(2), false, VecN::Zero(2)};
  if (d.norm() == 0.0) return result;  // a zero move is a no-op, as in the simulator
  std::unique_lock<std::mutex> lock(mutex_);
  executor_.begin_move(d, start, clock_.now_s());
  wait_until_done(lock);
  const CommandOutcome outcome = executor_.outcome();
  if (outcome.blocked) ++counts_.blocked;
  lock.unlock();
  result.displacement_m = VecN(odom_.pose().position() - start.position());
  result.blocked = outcome.blocked;
  if (outcome.blocked) result.contact_normal = VecN(outcome.contact_normal);
  ROS_DEBUG("move (%.3f, %.3f) from (%.3f, %.3f, yaw %.3f): %s, moved (%.3f, %.3f)", d.x(), d.y(), start.x, start.y,
            start.yaw, outcome.reason.c_str(), result.displacement_m.x(), result.displacement_m.y());
  return result;
}

void CmdVelDrive::hold(double duration_s) {
  if (!(duration_s >= 0.0 && std::isfinite(duration_s)))
    throw Error("rftaxis_ros: hold: the duration must be >= 0, got " + std::to_string(duration_s));
  check_stop();
  std::unique_lock<std::mutex> lock(mutex_);
  ++counts_.holds;
  executor_.begin_hold(duration_s, clock_.now_s());
  wait_until_done(lock);
}

void CmdVelDrive::publish(const Twist2& t) {
  geometry_msgs::Twist msg;
  msg.linear.x = t.vx;
  msg.linear.y = t.vy;
  msg.angular.z = t.wz;
  cmd_vel_.publish(msg);
  ++counts_.commands_published;
}

void CmdVelDrive::control_tick() {
  const double now = clock_.now_s();
  const bool fresh = gate_.fresh(now);
  const Pose2 pose = odom_.pose();
  const double pose_time = odom_.pose_time_s();
  std::lock_guard<std::mutex> lock(mutex_);
  if (halted_ || stop_) {
    publish({});
    return;
  }
  const bool was_waiting = std::string(executor_.state()) == "waiting";
  const Twist2 t = executor_.tick(now, pose, fresh, pose_time);
  const bool waiting = std::string(executor_.state()) == "waiting";
  if (waiting && !was_waiting) {
    ++counts_.stale_waits;
    ROS_WARN("inputs stale (%s%s): holding with a zero twist until they return",
             gate_.odom_fresh(now) ? "" : "no odometry ", gate_.rssi_fresh(now) ? "" : "no rssi");
  } else if (was_waiting && !waiting) {
    ROS_INFO("inputs back: resuming");
  }
  publish(t);
  if (!executor_.busy()) done_.notify_all();
}

void CmdVelDrive::halt() {
  std::lock_guard<std::mutex> lock(mutex_);
  halted_ = true;
  executor_.abort();
  publish({});
  done_.notify_all();
}

std::string CmdVelDrive::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return halted_ ? "stopped" : executor_.state();
}

// ---- MoveBaseDrive ----

MoveBaseDrive::MoveBaseDrive(const DriveSettings& settings, OdometryInput& odom, const InputGate& gate,
                             const RobotClock& clock, const std::atomic<bool>& stop)
    : RosDriveBase(settings, odom, gate, clock, stop), client_(settings.move_base_action, true) {
  auto last_log = std::chrono::steady_clock::now();
  ROS_INFO("waiting for the %s action server", settings.move_base_action.c_str());
  while (!client_.waitForServer(ros::Duration(0.1))) {
    check_stop();
    if (std::chrono::steady_clock::now() - last_log > std::chrono::seconds(5)) {
      ROS_WARN("still waiting for the %s action server", settings.move_base_action.c_str());
      last_log = std::chrono::steady_clock::now();
    }
  }
}

void MoveBaseDrive::wait_fresh() {
  if (gate_.fresh(clock_.now_s())) return;
  state_ = 3;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.stale_waits;
  }
  ROS_WARN("inputs stale: waiting until they return");
  while (!gate_.fresh(clock_.now_s())) {
    check_stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ROS_INFO("inputs back: resuming");
}

robot::MoveResult MoveBaseDrive::move_by(const VecN& displacement_m) {
  const Vec2 d = guarded(displacement_m);
  check_stop();
  const Pose2 start = odom_.pose();
  robot::MoveResult result{VecN::Zero(2), false, VecN::Zero(2)};
  if (d.norm() == 0.0) return result;
  const Vec2 target = start.position() + d;
  bool succeeded = false;
  for (int attempt = 0; attempt < 8 && !succeeded; ++attempt) {
    wait_fresh();
    state_ = 1;
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = odom_.frame_id();
    goal.target_pose.header.stamp = ros::Time::now();
    const Vec2 raw = odom_.to_raw(target);
    const Vec2 raw_from = odom_.to_raw(odom_.pose().position());
    const double yaw = std::atan2(raw.y() - raw_from.y(), raw.x() - raw_from.x());
    goal.target_pose.pose.position.x = raw.x();
    goal.target_pose.pose.position.y = raw.y();
    goal.target_pose.pose.orientation.z = std::sin(yaw / 2);
    goal.target_pose.pose.orientation.w = std::cos(yaw / 2);
    client_.sendGoal(goal);
    const double deadline = clock_.now_s() + settings_.move_base_timeout_s;
    bool stale = false;
    while (!client_.getState().isDone()) {
      if (stop_) {
        client_.cancelGoal();
        throw Interrupted();
      }
      if (clock_.now_s() > deadline) break;
      if (!gate_.fresh(clock_.now_s())) {
        stale = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!client_.getState().isDone()) client_.cancelGoal();
    succeeded = client_.getState() == actionlib::SimpleClientGoalState::SUCCEEDED;
    if (!stale) break;  // a timeout or a failed goal: blocked; a stale pause: send it again
  }
  state_ = 0;
  result.displacement_m = VecN(odom_.pose().position() - start.position());
  result.blocked = !succeeded;
  if (!succeeded) {
    result.contact_normal = VecN(-d / d.norm());
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.blocked;
  }
  return result;
}

void MoveBaseDrive::hold(double duration_s) {
  if (!(duration_s >= 0.0 && std::isfinite(duration_s)))
    throw Error("rftaxis_ros: hold: the duration must be >= 0, got " + std::to_string(duration_s));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counts_.holds;
  }
  double remaining = duration_s;
  double last = clock_.now_s();
  state_ = 2;
  while (remaining > 0.0) {
    check_stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const double now = clock_.now_s();
    if (gate_.fresh(now)) remaining -= now - last;  // a stale pause does not count
    last = now;
  }
  state_ = 0;
}

void MoveBaseDrive::halt() {
  state_ = 4;
  client_.cancelAllGoals();
}

std::string MoveBaseDrive::state() const {
  switch (state_.load()) {
    case 1:
      return "moving";
    case 2:
      return "holding";
    case 3:
      return "waiting";
    case 4:
      return "stopped";
    default:
      return "idle";
  }
}

}  // namespace rftaxis::ros_adapter
