#include "velocity_control.hpp"

#include <algorithm>
#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::ros_adapter {

namespace {
constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const char* key, const std::string& reason, double value) {
  if (!ok) throw ConfigError("rftaxis_ros", 0, key, reason + ", got " + std::to_string(value));
}
}  // namespace

void ControlLimits::validate() const {
  require(max_speed_mps > 0.0 && std::isfinite(max_speed_mps), "~max_speed_mps", "must be > 0", max_speed_mps);
  require(max_turn_rate_radps > 0.0 && std::isfinite(max_turn_rate_radps), "~max_turn_rate_radps", "must be > 0",
          max_turn_rate_radps);
  require(goal_tolerance_m > 0.0 && std::isfinite(goal_tolerance_m), "~goal_tolerance_m", "must be > 0",
          goal_tolerance_m);
  require(heading_gain > 0.0 && std::isfinite(heading_gain), "~heading_gain", "must be > 0", heading_gain);
  require(cross_gain > 0.0 && std::isfinite(cross_gain), "~cross_gain", "must be > 0", cross_gain);
  require(align_rad > 0.0 && align_rad <= kPi / 2, "~align_rad", "must be in (0, pi/2]", align_rad);
  require(stall_time_s > 0.0 && std::isfinite(stall_time_s), "~stall_time_s", "must be > 0", stall_time_s);
  require(stall_distance_m > 0.0 && std::isfinite(stall_distance_m), "~stall_distance_m", "must be > 0",
          stall_distance_m);
}

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

Twist2 twist_toward(const Pose2& pose, const Vec2& from, const Vec2& target, const ControlLimits& l, double dt_s) {
  const Vec2 e = target - pose.position();
  const double dist = e.norm();
  if (!(dist > l.goal_tolerance_m)) return {};
  if (l.holonomic) {
    const Vec2 v = e / dist * std::min(l.max_speed_mps, dist / dt_s);
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), 0.0};
  }
  // The segment's direction; a degenerate segment (or one already behind): the bearing to the target.
  Vec2 u = target - from;
  if (u.norm() < 1e-9 || e.dot(u) <= 0.0) u = e;
  u.normalize();
  const double along = std::max(0.0, e.dot(u));
  const double cross = u.x() * (pose.y - from.y()) - u.y() * (pose.x - from.x());  // left of the segment > 0
  double heading = std::atan2(u.y(), u.x());
  double direction = 1.0;
  if (l.reverse && std::abs(wrap_angle(heading - pose.yaw)) > kPi / 2) {
    heading += kPi;  // back along the segment
    direction = -1.0;
  }
  // Steer back toward the line: left of it (cross > 0) means turning right when driving forward.
  const double delta = wrap_angle(heading - direction * std::atan(l.cross_gain * cross) - pose.yaw);
  Twist2 t;
  t.wz = std::clamp(l.heading_gain * delta, -l.max_turn_rate_radps, l.max_turn_rate_radps);
  if (std::abs(delta) <= l.align_rad) t.vx = direction * std::min(l.max_speed_mps, along / dt_s) * std::cos(delta);
  return t;
}

CommandExecutor::CommandExecutor(ControlLimits limits, double control_period_s)
    : limits_(limits), period_s_(control_period_s) {
  limits_.validate();
  if (!(control_period_s > 0.0 && std::isfinite(control_period_s)))
    throw ConfigError("rftaxis_ros", 0, "~control_rate_hz", "must be > 0");
}

void CommandExecutor::begin_move(const Vec2& displacement, const Pose2& pose, double now_s) {
  const bool chained = phase_ == Phase::kIdle && now_s <= chain_until_s_;
  phase_ = Phase::kMove;
  from_ = chained ? target_ : pose.position();
  target_ = from_ + displacement;
  const double dist = displacement.norm();
  // Time to drive it twice over, turn half round, and notice a stall.
  deadline_s_ =
      now_s + 2.0 * dist / limits_.max_speed_mps + kPi / limits_.max_turn_rate_radps + limits_.stall_time_s + 2.0;
  stall_ref_ = pose.position();
  stall_ref_s_ = now_s;
  stall_ref_pose_s_ = std::nan("");
  last_tick_s_ = now_s;
  outcome_ = {};
}

void CommandExecutor::begin_hold(double duration_s, double now_s) {
  phase_ = Phase::kHold;
  chain_until_s_ = -1e300;
  hold_end_s_ = now_s + std::max(0.0, duration_s);
  last_tick_s_ = now_s;
  coast_ = 0;
  outcome_ = {};
}

void CommandExecutor::abort() {
  phase_ = Phase::kIdle;
  chain_until_s_ = -1e300;
  coast_ = 0;
  last_ = {};
}

void CommandExecutor::finish(bool blocked, const char* reason) {
  outcome_.blocked = blocked;
  outcome_.reason = reason;
  outcome_.contact_normal = Vec2::Zero();
  if (blocked && phase_ == Phase::kMove) {
    const Vec2 d = target_ - from_;
    if (d.norm() > 0.0) outcome_.contact_normal = -d / d.norm();
  }
  phase_ = Phase::kIdle;
  if (blocked) chain_until_s_ = -1e300;
}

Twist2 CommandExecutor::tick(double now_s, const Pose2& pose, bool inputs_fresh, double pose_time_s) {
  if (std::isnan(pose_time_s)) pose_time_s = now_s;
  const double elapsed = std::max(0.0, now_s - last_tick_s_);
  last_tick_s_ = now_s;
  waiting_ = !inputs_fresh && phase_ != Phase::kIdle;
  if (!inputs_fresh) {
    // The command waits: a hold is extended, a move's clocks (stall, time limit) stand still.
    if (phase_ == Phase::kHold) hold_end_s_ += elapsed;
    if (phase_ == Phase::kMove) deadline_s_ += elapsed, stall_ref_s_ += elapsed;
    coast_ = 0;
    last_ = {};
    return last_;
  }
  switch (phase_) {
    case Phase::kIdle:
      if (coast_ > 0) {
        --coast_;
        return last_;
      }
      last_ = {};
      return last_;
    case Phase::kHold:
      if (now_s >= hold_end_s_) finish(false, "held");
      last_ = {};
      return last_;
    case Phase::kMove:
      break;
  }
  const Vec2 remaining = target_ - pose.position();
  const double dist = remaining.norm();
  const bool passed = remaining.dot(target_ - from_) <= 0.0;
  if (dist <= limits_.goal_tolerance_m || (passed && dist <= std::max(0.3, 10.0 * limits_.goal_tolerance_m))) {
    finish(false, "arrived");
    coast_ = 1;  // keep rolling for one period: the next move of a chain usually comes before it ends
    chain_until_s_ = now_s + 1.5 * period_s_;
    return last_;
  }
  Vec2 u =
      (target_ - from_).norm() > 1e-9 ? Vec2((target_ - from_).normalized()) : Vec2(remaining / std::max(dist, 1e-9));
  double along = remaining.dot(u);
  if (along <= 1.5 * limits_.max_speed_mps * period_s_ && dist > std::max(0.3, 10.0 * limits_.goal_tolerance_m)) {
    // At the end of the segment but beside the target (a cross-track error the line follower did not
    // take out, e.g. on a long move of a lagging differential base): the target is not reached; a
    // new segment from here to it (issue 26: moves "arrived" up to a metre beside their target).
    from_ = pose.position();
    u = remaining / dist;
    along = dist;
  }
  const Twist2 t = twist_toward(pose, from_, target_, limits_, period_s_);
  if (along <= 1.5 * limits_.max_speed_mps * period_s_ && (t.vx != 0.0 || t.vy != 0.0)) {
    // It gets there, or within half a period's drive, with this twist: the command is over, and the
    // next one chains on from the target (so what is left is not lost).
    finish(false, "arrived");
    coast_ = 1;
    chain_until_s_ = now_s + 1.5 * period_s_;
    last_ = t;
    return last_;
  }
  if (now_s > deadline_s_) {
    finish(true, "timeout");
    last_ = {};
    return last_;
  }
  if (std::isnan(stall_ref_pose_s_)) stall_ref_pose_s_ = pose_time_s;
  if ((pose.position() - stall_ref_).norm() >= limits_.stall_distance_m) {
    stall_ref_ = pose.position();
    stall_ref_s_ = now_s;
    stall_ref_pose_s_ = pose_time_s;
  }
  if (t.vx == 0.0 && t.vy == 0.0)
    stall_ref_s_ = now_s, stall_ref_pose_s_ = pose_time_s;  // turning in place is not a stall
  // Stalled: no progress over stall_time_s by the clock and by the odometry's own stamps.
  if (now_s - stall_ref_s_ >= limits_.stall_time_s && pose_time_s - stall_ref_pose_s_ >= limits_.stall_time_s) {
    finish(true, "stalled");
    last_ = {};
    return last_;
  }
  last_ = t;
  return last_;
}

const char* CommandExecutor::state() const {
  if (waiting_) return "waiting";
  switch (phase_) {
    case Phase::kMove:
      return "moving";
    case Phase::kHold:
      return "holding";
    default:
      return "idle";
  }
}

}  // namespace rftaxis::ros_adapter
