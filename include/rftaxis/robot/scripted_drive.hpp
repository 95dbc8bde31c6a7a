#pragma once
// A Drive that does exactly what it is told: for replaying a capture against the taxis loop, for
// dry runs on a bench (the robot on blocks, a capture or a live monitor interface feeding the
// RssiSource), and as the reference a hardware driver is compared with.
//
// Motion: move_by(d) takes |d| / speed_mps and ends exactly at odometry + d; hold(t) takes t.
// Odometry is the sum of the commanded moves, piecewise linear in time between the knots at the
// start and end of each command, so odometry_at(t) interpolates along the moves (constant while
// holding, and before the first / after the last knot).
//
// Clock: by default a simulated clock that advances by each command's duration (instantly, no
// sleeping), which is what a file replay needs. With a RealTimeClock the commands block for their
// duration and now_s() reads that clock, so frames stamped by a live capture (CLOCK_REALTIME)
// line up with the drive's timeline: the capture source must use the same clock
// (CaptureSourceOptions::follow(clock), robot/capture_source.hpp).
#include <chrono>
#include <deque>
#include <functional>

#include "rftaxis/robot/interfaces.hpp"

namespace rftaxis::robot {

/// The robot's clock on hardware: seconds on the steady clock since construction, plus the Unix
/// time of that instant so that capture time stamps (system clock) can be mapped onto it. The
/// system clock may be slewed by NTP while the steady clock is not; over an episode of minutes the
/// difference is a few ms at most (a 500 ppm slew limit), far below a packet period.
class RealTimeClock {
 public:
  RealTimeClock()
      : start_(std::chrono::steady_clock::now()),
        epoch_s_(std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count()) {}
  /// Seconds since construction.
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  /// The steady-clock instant of robot time `robot_s` (for deadlines).
  std::chrono::steady_clock::time_point steady_at(double robot_s) const {
    return start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                        std::chrono::duration<double>(robot_s));
  }
  /// Unix time [s] of robot time 0.
  double epoch_s() const { return epoch_s_; }

 private:
  std::chrono::steady_clock::time_point start_;
  double epoch_s_;
};

struct ScriptedDriveOptions {
  double speed_mps = 0.5;  ///< > 0: how long a move takes (|d| / speed)
  int dimensions = 2;      ///< 2 or 3
  /// Odometry history kept for odometry_at [s] (> 0); older knots are forgotten, so the memory
  /// stays bounded over a long run. The loop asks for times within the last leg only.
  double history_s = 120.0;
  /// Null: a simulated clock. Otherwise commands block in real time and now_s() reads this clock,
  /// which must outlive the drive.
  const RealTimeClock* clock = nullptr;
  /// Throws rftaxis::Error naming the option and its value.
  void validate() const;
};

/// One executed command, as the observer sees it.
struct DriveCommand {
  enum class Kind { kMove, kHold };
  Kind kind = Kind::kMove;
  double start_s = 0.0, end_s = 0.0;  ///< on the drive's clock
  VecN displacement_m;                ///< zero for a hold
  VecN odometry_end;                  ///< odometry after the command
};

class ScriptedDrive final : public Drive {
 public:
  /// Starts at odometry `start` (zeros when empty) at time 0 (or the clock's now).
  explicit ScriptedDrive(ScriptedDriveOptions options = {}, const VecN& start = VecN());

  /// Throws rftaxis::Error when d is not finite or not of the drive's dimension: a robot must
  /// never be sent an undefined move. A zero move is a no-op (no time, no command), as in the
  /// simulator.
  MoveResult move_by(const VecN& displacement_m) override;
  /// Throws rftaxis::Error unless duration_s >= 0 and finite.
  void hold(double duration_s) override;
  double now_s() const override;
  VecN odometry_at(double time_s) const override;
  VecN odometry() const override { return odometry_; }
  int dimensions() const override { return options_.dimensions; }

  /// Counters since construction.
  long moves() const { return moves_; }
  long holds() const { return holds_; }
  double distance_m() const { return distance_m_; }  ///< sum of |d| over the moves

  /// Called after every command (for dry-run logs and tests); may be empty.
  using CommandObserver = std::function<void(const DriveCommand&)>;
  void set_command_observer(CommandObserver observer) { observer_ = std::move(observer); }

 private:
  struct Knot {
    double time_s;
    VecN odometry;
  };
  void execute(DriveCommand::Kind kind, const VecN& displacement_m, double duration_s);

  ScriptedDriveOptions options_;
  VecN odometry_;
  double clock_s_ = 0.0;  // simulated clock; unused with a RealTimeClock
  std::deque<Knot> path_;
  long moves_ = 0, holds_ = 0;
  double distance_m_ = 0.0;
  CommandObserver observer_;
};

}  // namespace rftaxis::robot
