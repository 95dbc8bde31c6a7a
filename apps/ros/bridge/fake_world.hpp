#pragma once
// The simulated robot and radio of a scenario episode (robot::SimulatedRobot over
// experiment::episode_channel and the scenario's floor plan), stepped by a velocity-driven base:
// what rftaxis_fake_robot wraps. C++17-clean (see taxis_bridge.hpp for why).
//
// The world of episode `index` under master seed `seed` is exactly the one `rftaxis simulate
// --seed seed` gives its episode `index` (channel, motor and sensor streams), so a ROS run can be
// compared with the simulator's on the same worlds.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/robot/interfaces.hpp"

namespace rftaxis::ros_bridge {

struct FakeWorldInfo {
  std::vector<std::string> node_names;  ///< index = RssiReading::node
  double speed_mps = 0.5;               ///< the base's top speed (robot.speed_mps)
  double packet_rate_hz = 30.0;
  double success_radius_m = 1.0;
  double radius_m = 0.2;        ///< robot.radius_m
  Vec3 start = Vec3::Zero();    ///< world frame, where odometry is zero
  Vec3 optimum = Vec3::Zero();  ///< the objective's optimum on the large-scale field (world frame)
  std::uint64_t seed = 1, episode = 0;
};

/// Counters the simulator knows (robot::TrueState).
struct FakeWorldTruth {
  Vec3 position = Vec3::Zero();  ///< world frame
  double path_length_m = 0.0;
  long packets_sent = 0, packets_received = 0, contacts = 0, blocked_moves = 0;
};

class FakeWorld {
 public:
  /// Reads the scenario (a 2D ground robot); `seed` 0 means the scenario's own seed. Throws
  /// rftaxis::ConfigError.
  FakeWorld(const std::string& scenario_file, std::uint64_t seed, std::uint64_t episode);
  ~FakeWorld();
  FakeWorld(const FakeWorld&) = delete;
  FakeWorld& operator=(const FakeWorld&) = delete;

  const FakeWorldInfo& info() const;
  /// Moves by `displacement_m` (world axes; shortened to speed_mps * duration_s) and then stands
  /// for the rest of `duration_s` (> 0), so the clock advances by exactly duration_s. A move
  /// stopped by an obstacle reports it (MoveResult::blocked).
  robot::MoveResult step(const Vec2& displacement_m, double duration_s);
  /// Readings of packets heard up to until_s (<= now_s()), in time order.
  void poll(double until_s, std::vector<robot::RssiReading>& out);
  double now_s() const;
  /// The robot's own odometry (zero at the start, world axes; drifts with robot.motor_noise).
  Vec2 odometry() const;
  FakeWorldTruth truth() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rftaxis::ros_bridge
