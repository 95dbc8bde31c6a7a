#pragma once
// The odometry the loop sees, from the base's odometry messages: a bounded history of poses on
// the robot's clock, interpolated for Drive::odometry_at, with jumps removed. Pure C++17.
//
// Frames. The base reports poses in its odometry frame ("raw"). The loop's frame is raw mapped by
// a rigid transform T (identity until a jump): loop = R(phi) raw + t. A jump is a step between
// two consecutive poses that the base cannot have driven: farther than
// max_speed_mps * dt + jump_m, or a turn larger than max_turn_rate_radps * dt + jump_rad (an
// odometry reset, a relocalisation, a glitch). It is logged and removed: T is updated so that the
// new pose maps onto the previous loop pose, and the loop's path stays continuous; a spike and
// back is two jumps that cancel. Poses stamped at or before the last, and non-finite poses, are
// dropped. Estimates go back to the raw frame with to_raw().
#include <cstdint>
#include <deque>

#include "rftaxis/core/vec.hpp"
#include "velocity_control.hpp"

namespace rftaxis::ros_adapter {

struct OdometryLimits {
  double max_speed_mps = 0.5;  ///< the base's top speed
  double max_turn_rate_radps = 1.5;
  double jump_m = 0.5;       ///< > 0: slack over what the base can drive between two poses
  double jump_rad = 0.5;     ///< > 0
  double history_s = 120.0;  ///< > 0: poses kept for odometry_at
};

struct OdometryCounts {
  std::uint64_t accepted = 0, jumps = 0, out_of_order = 0, non_finite = 0;
};

class OdometryTrack {
 public:
  enum class Added { kAccepted, kJump, kOutOfOrder, kNonFinite };
  explicit OdometryTrack(OdometryLimits limits);

  /// A raw pose stamped at robot time time_s. kJump: accepted after re-basing.
  Added add(double time_s, const Pose2& raw);

  bool empty() const { return history_.empty(); }
  /// The latest pose, loop frame (zero when empty).
  Pose2 latest() const;
  double latest_time_s() const { return history_.empty() ? 0.0 : history_.back().time_s; }
  /// Loop-frame position at time_s: interpolated between the poses around it; the first/last
  /// pose outside the history.
  Vec2 position_at(double time_s) const;
  /// A loop-frame point in the raw frame (the base's odometry frame of its latest pose).
  Vec2 to_raw(const Vec2& loop) const;
  const OdometryCounts& counts() const { return counts_; }

 private:
  struct Sample {
    double time_s;
    Pose2 loop;
  };
  Pose2 map(const Pose2& raw) const;

  OdometryLimits limits_;
  double phi_ = 0.0;       // T: rotation
  Vec2 t_ = Vec2::Zero();  // T: translation
  Pose2 last_raw_;
  std::deque<Sample> history_;
  OdometryCounts counts_;
};

}  // namespace rftaxis::ros_adapter
