#pragma once
// The base controller behind CmdVelDrive, free of ROS: a velocity law that takes a base from its
// odometry pose to a point, and the executor of one Drive command (a move or a hold) at a time,
// ticked at the control rate. Pure C++17, unit-tested against a simulated base.
//
// Velocity law (base frame, limits as given), for a move along the segment from -> target:
//  - holonomic: v = e/|e| min(v_max, |e|/dt), e = target - position; no rotation.
//  - differential: a line follower (Stanley's law, Thrun et al. 2006, J. Field Robotics 23(9)):
//    desired heading = the segment's direction turned back toward the segment by
//    atan(k_cross * cross-track error), taken modulo pi when reversing is allowed (a target behind
//    is reached backing up, so a sweep back and forth never turns); heading error delta,
//    w = clamp(k_heading delta, +-w_max); v = min(v_max, s/dt) cos(delta) with s the distance
//    left along the segment, when |delta| <= align_rad, else 0 (turn in place first). Following
//    the segment's direction rather than the bearing to its end keeps the heading steady as the
//    base closes in on a target a few centimetres away (a chain of short moves), and s/dt lets it
//    arrive in one control period when it can.
// Command completion (goal_tolerance_m = tol): within tol of the target, or past it (beyond the
// line through the target across the segment) within max(0.3 m, 10 tol), or, driving at it, close enough
// to arrive within 1.5 control periods (the twist that gets it there, or nearly, is the last one). The base
// coasts on that twist for at most one period; a move begun within it continues from the previous
// target rather than from where the base is on the way, so a chain of short moves (continuous
// taxis) runs at speed without stopping and without losing length.
// A move that makes no progress (less than stall_distance_m over stall_time_s while driving) is
// blocked: what a bumper would report. A move that takes longer than its time limit is blocked.
// While the inputs are stale (no odometry or no RSSI) the twist is zero and the command waits:
// a hold is extended by the time it waited, a move resumes where it stopped.
#include <cmath>
#include <string>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::ros_adapter {

struct Pose2 {
  double x = 0.0, y = 0.0, yaw = 0.0;
  Vec2 position() const { return {x, y}; }
};

/// A velocity command in the base frame: vx forward, vy left, wz counter-clockwise.
struct Twist2 {
  double vx = 0.0, vy = 0.0, wz = 0.0;
  bool is_zero() const { return vx == 0.0 && vy == 0.0 && wz == 0.0; }
};

struct ControlLimits {
  double max_speed_mps = 0.5;        ///< > 0
  double max_turn_rate_radps = 1.5;  ///< > 0
  double goal_tolerance_m = 0.03;    ///< > 0
  double heading_gain = 3.0;         ///< [1/s] > 0: turn rate per radian of heading error
  double cross_gain = 2.0;           ///< [1/m] > 0: heading correction per metre off the segment
  double align_rad = 0.5;            ///< differential: turn in place above this heading error, in (0, pi/2]
  bool holonomic = false;
  bool reverse = true;             ///< differential: back up to targets behind
  double stall_time_s = 0.3;       ///< > 0 (the node's default: max(0.3, 4 stall_distance_m / max_speed_mps))
  double stall_distance_m = 0.05;  ///< > 0
  /// Throws rftaxis::ConfigError naming the parameter (as the node spells it, "~max_speed_mps").
  void validate() const;
};

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

/// The twist that takes a base at `pose` along the segment from -> target (odometry frame) when
/// applied for one control period dt_s. Zero within the goal tolerance of the target.
Twist2 twist_toward(const Pose2& pose, const Vec2& from, const Vec2& target, const ControlLimits& limits, double dt_s);

/// How a command ended.
struct CommandOutcome {
  bool blocked = false;
  Vec2 contact_normal = Vec2::Zero();  ///< blocked: -(unit direction of the move), the bumper's guess
  std::string reason;                  ///< "arrived", "held", "stalled", "timeout"
};

class CommandExecutor {
 public:
  CommandExecutor(ControlLimits limits, double control_period_s);

  /// Starts a move by `displacement` (odometry frame) from `pose`, or from the previous target when
  /// the previous move ended less than a period ago (replaces any command in progress).
  void begin_move(const Vec2& displacement, const Pose2& pose, double now_s);
  /// Starts a hold of duration_s >= 0.
  void begin_hold(double duration_s, double now_s);
  /// One control period: the twist to publish now. `inputs_fresh` false: zero twist, the command
  /// waits. Completes the command when it is over (busy() turns false). `pose_time_s`: the stamp
  /// of `pose` (NaN: now_s). A stall needs stall_time_s of both clocks: odometry that arrives late
  /// (a starved subscriber) shows no progress for a while without the base having stopped.
  Twist2 tick(double now_s, const Pose2& pose, bool inputs_fresh, double pose_time_s = std::nan(""));
  /// Ends whatever runs (shutdown): the next ticks give zero.
  void abort();

  bool busy() const { return phase_ != Phase::kIdle; }
  const CommandOutcome& outcome() const { return outcome_; }
  /// "idle", "moving", "holding", "waiting" (a command paused for stale inputs).
  const char* state() const;
  const ControlLimits& limits() const { return limits_; }

 private:
  enum class Phase { kIdle, kMove, kHold };
  void finish(bool blocked, const char* reason);

  ControlLimits limits_;
  double period_s_;
  Phase phase_ = Phase::kIdle;
  bool waiting_ = false;
  Vec2 target_ = Vec2::Zero(), from_ = Vec2::Zero();
  double hold_end_s_ = 0.0, deadline_s_ = 0.0, last_tick_s_ = 0.0;
  Vec2 stall_ref_ = Vec2::Zero();
  double stall_ref_s_ = 0.0;
  double stall_ref_pose_s_ = std::nan("");  // the pose stamp at stall_ref_ (NaN: set at the next tick)
  Twist2 last_{};
  int coast_ = 0;
  double chain_until_s_ = -1e300;  // a move begun before this continues from target_
  CommandOutcome outcome_;
};

}  // namespace rftaxis::ros_adapter
