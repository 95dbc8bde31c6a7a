#pragma once
// The two small interfaces through which a taxis loop reaches the world. The simulator implements
// both (robot/simulated_robot.hpp); on hardware a capture (io) feeds an RssiSource and a vendor or
// ROS driver implements Drive (docs/robot.md shows how). The loop only ever sees odometry in the
// robot's local frame and timestamped readings: never the true position.
#include <cstdint>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::robot {

/// One packet heard: when, from which node (index into the scenario's nodes), and its RSSI.
struct RssiReading {
  double time_s = 0.0;
  std::uint32_t node = 0;
  double rssi_dbm = 0.0;
};

/// Where the packets come from: a simulated receiver, a pcap replay, a live monitor interface.
class RssiSource {
 public:
  virtual ~RssiSource() = default;
  /// Appends, in time order, every reading that arrived in (last poll, until_s]. Lost packets
  /// are simply absent.
  virtual void poll(double until_s, std::vector<RssiReading>& out) = 0;
};

/// What a move did, as the base senses it: the displacement its odometry measured, and whether it
/// was stopped by contact (a bumper) before the end, with the direction of that contact.
struct MoveResult {
  VecN displacement_m;  ///< achieved, odometry frame (the command's when not blocked)
  bool blocked = false;
  /// Blocked: unit vector from the obstacle toward the robot, odometry frame (a bumper ring's
  /// contact direction). Zero otherwise.
  VecN contact_normal;
};

/// How the robot moves. Displacements are in the local odometry frame; calls block until done.
class Drive {
 public:
  virtual ~Drive() = default;
  /// Moves by `displacement_m` at the platform's speed (the robot measures while it moves), or
  /// until it is stopped by contact; says which.
  virtual MoveResult move_by(const VecN& displacement_m) = 0;
  /// Stays where it is for `duration_s` (hovering, for a flying robot).
  virtual void hold(double duration_s) = 0;
  /// The robot's clock [s].
  virtual double now_s() const = 0;
  /// Odometry position at time t (t within the recent past; interpolated along the moves).
  virtual VecN odometry_at(double time_s) const = 0;
  /// Odometry position now.
  virtual VecN odometry() const = 0;
  /// Dimension of the space it moves in (2 or 3).
  virtual int dimensions() const = 0;
};

}  // namespace rftaxis::robot
