#pragma once
// A simulated robot in a simulated radio channel: implements Drive and RssiSource over one shared
// true state, so the taxis loop runs unchanged on simulation and on hardware.
//
// Motion (docs/models.md, "Robot"): a commanded move by d ends at x + d + e with
// e ~ N(0, motor_noise^2 |d| I) (a random walk in the distance moved) unless the robot's disc meets
// an obstacle of the floor plan (a blocking wall, a map's blocked cell, the bounds) on the way: then
// it stops at contact, a fraction f of the way (world::FloorPlan::sweep, exact however long the
// move). Odometry integrates what the robot believes it did, f times the commanded move: exact over
// one move up to f e, drifting globally like a random walk. move_by reports f d, the contact and its
// direction (MoveResult), as a base with wheel encoders and a bumper ring senses them.
// Heading drift (heading_noise_rad > 0): the base's true heading departs from the one its odometry
// integrates by a random walk in the distance moved, phi += N(0, heading_noise_rad^2 |d|) per move
// (drawn after the move's position error, from the same motor stream; none when 0, so every stream
// is as without it). A commanded move d then goes R(phi) d in the world, the odometry still counts
// d, and the bumper's contact normal reaches the robot rotated by -phi: dead reckoning bends.
// Packets: every node transmits at packet_rate_hz from its own phase; the reading is the channel at
// the antenna position at that instant (the true path, interpolated), through the receiver model.
// A flying robot's antenna is displaced by hover jitter, i.i.d. N(0, hover_jitter_m^2) per axis and
// per packet (what turns the spatially frozen fading into noise when jitter > lambda).
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/radio/channel.hpp"
#include "rftaxis/radio/measurement.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/world/floor_plan.hpp"

namespace rftaxis::robot {

struct PlatformSpec {
  bool flying = false;
  double speed_mps = 0.5;
  double motor_noise = 0.02;      ///< [m / sqrt(m)]
  double heading_noise_rad = 0.0; ///< [rad / sqrt(m)]: odometry heading error per sqrt(metre moved)
  double hover_jitter_m = 0.0;    ///< flying only
  int dimensions = 2;
  void validate() const;
};

/// Per-episode counters the simulator knows and the robot does not.
/// How far clear of every obstacle (beyond its radius) a robot must get to end a contact [m]: ten
/// times the motor noise of a 5 cm control step at 0.02 m/sqrt(m) (4.5 mm), well under a probe leg.
inline constexpr double kContactRelease_m = 0.05;

struct TrueState {
  Vec3 position = Vec3::Zero();
  double path_length_m = 0.0;  ///< true distance moved
  long packets_sent = 0, packets_received = 0;
  /// Times the robot came into contact with an obstacle: a blocked move while not already in
  /// contact. A contact lasts until the robot is more than kContactRelease_m clear of every
  /// obstacle (beyond its radius), so a robot pressing or sliding along a wall for many moves makes
  /// one contact, though the motor noise of each slide lifts it off by millimetres.
  long contacts = 0;
  long blocked_moves = 0;      ///< moves stopped by an obstacle
  /// The true heading minus the one odometry integrates (x-y plane) [rad]: 0 without heading drift.
  double heading_error_rad = 0.0;
};

class SimulatedRobot final : public Drive, public RssiSource {
 public:
  /// The channel and the floor plan must outlive the robot. motor/sensor seeds: independent
  /// streams. Throws rftaxis::Error when the start is not free on the floor plan.
  SimulatedRobot(const radio::Channel& channel, const radio::MeasurementSpec& measurement, PlatformSpec platform,
                 const world::FloorPlan& floor, const Vec3& start, std::uint64_t motor_seed,
                 std::uint64_t sensor_seed);

  // Drive
  MoveResult move_by(const VecN& displacement_m) override;
  void hold(double duration_s) override;
  double now_s() const override { return clock_s_; }
  VecN odometry_at(double time_s) const override;
  VecN odometry() const override { return from_vec3(odometry_, platform_.dimensions); }
  int dimensions() const override { return platform_.dimensions; }
  // RssiSource
  void poll(double until_s, std::vector<RssiReading>& out) override;

  /// Ground truth, for scoring and pictures only.
  const TrueState& truth() const { return truth_; }
  Vec3 true_position_at(double time_s) const;
  /// Called after every move with (time, true position, odometry) for traces; may be empty.
  using MoveObserver = std::function<void(double, const Vec3&, const Vec3&)>;
  void set_move_observer(MoveObserver observer) { observer_ = std::move(observer); }
  /// Called for every packet received, with where the antenna really was (hover jitter included).
  using PacketObserver = std::function<void(const RssiReading&, const Vec3& antenna)>;
  void set_packet_observer(PacketObserver observer) { packet_observer_ = std::move(observer); }
  /// Called at every contact (TrueState::contacts), with its time and the robot's true position.
  using ContactObserver = std::function<void(double, const Vec3&)>;
  void set_contact_observer(ContactObserver observer) { contact_observer_ = std::move(observer); }

 private:
  struct Knot {  // the path is piecewise linear between knots
    double time_s;
    Vec3 true_position, odometry;
  };
  void append_knot();
  void forget_before(double time_s);

  const radio::Channel* channel_;
  const world::FloorPlan* floor_;
  ContactObserver contact_observer_;
  radio::Receiver receiver_;
  PlatformSpec platform_;
  Rng motor_rng_, sensor_rng_;
  TrueState truth_;
  Vec3 odometry_ = Vec3::Zero();
  PacketObserver packet_observer_;
  double clock_s_ = 0.0;
  std::deque<Knot> path_;
  bool in_contact_ = false;  // in a contact (TrueState::contacts): blocked since last clear by kContactRelease_m
  std::vector<double> next_packet_s_;  // per node
  double polled_until_s_ = 0.0;
  MoveObserver observer_;
};

}  // namespace rftaxis::robot
