#include "fake_world.hpp"

#include <algorithm>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/robot/simulated_robot.hpp"
#include "rftaxis/seek/objective.hpp"

namespace rftaxis::ros_bridge {

struct FakeWorld::Impl {
  Impl(experiment::Scenario s, std::uint64_t master_seed, std::uint64_t index)
      : scenario(std::move(s)),
        floor(experiment::make_floor(scenario)),
        channel(experiment::episode_channel(scenario, master_seed, index)),
        robot(channel, scenario.measurement, platform(scenario), floor->plan, scenario.robot.start,
              derive_seed(experiment::episode_seed(master_seed, index), Stream::kMotor),
              derive_seed(experiment::episode_seed(master_seed, index), Stream::kSensor)) {}

  static robot::PlatformSpec platform(const experiment::Scenario& s) {
    robot::PlatformSpec p;
    p.speed_mps = s.robot.speed_mps;
    p.motor_noise = s.robot.motor_noise;
    p.heading_noise_rad = s.robot.heading_noise_rad;
    p.dimensions = 2;
    return p;
  }

  experiment::Scenario scenario;
  std::shared_ptr<const experiment::Floor> floor;
  radio::Channel channel;
  robot::SimulatedRobot robot;
  FakeWorldInfo info;
};

FakeWorld::FakeWorld(const std::string& scenario_file, std::uint64_t seed, std::uint64_t episode) {
  experiment::Scenario s = experiment::load_scenario(scenario_file);
  if (s.world.dimensions != 2)
    throw ConfigError(scenario_file, 0, "world.dimensions", "the fake robot is a ground base: must be 2");
  if (s.robot.platform != experiment::RobotSpec::Platform::kGround)
    throw ConfigError(scenario_file, 0, "robot.platform", "the fake robot is a ground base: must be ground");
  const std::uint64_t master = seed == 0 ? s.seed : seed;
  impl_ = std::make_unique<Impl>(std::move(s), master, episode);
  const experiment::Scenario& sc = impl_->scenario;
  FakeWorldInfo& i = impl_->info;
  for (const auto& n : sc.channel.nodes) i.node_names.push_back(n.name);
  i.speed_mps = sc.robot.speed_mps;
  i.packet_rate_hz = sc.measurement.packet_rate_hz;
  i.success_radius_m = sc.success_radius_m;
  i.radius_m = sc.robot.radius_m;
  i.start = sc.robot.start;
  i.start.z() = 0.0;
  const seek::Objective objective = experiment::make_objective(sc, impl_->channel);
  i.optimum = seek::large_scale_optimum(objective, impl_->channel, sc.world.bounds_min, sc.world.bounds_max, 2);
  i.seed = master;
  i.episode = episode;
}

FakeWorld::~FakeWorld() = default;

const FakeWorldInfo& FakeWorld::info() const { return impl_->info; }

robot::MoveResult FakeWorld::step(const Vec2& displacement_m, double duration_s) {
  if (!(duration_s > 0.0)) throw Error("FakeWorld::step: duration_s must be > 0");
  robot::SimulatedRobot& r = impl_->robot;
  const double end_s = r.now_s() + duration_s;
  Vec2 d = displacement_m;
  const double reach = impl_->info.speed_mps * duration_s;
  if (d.norm() > reach) d *= reach / d.norm();
  robot::MoveResult m{VecN::Zero(2), false, VecN::Zero(2)};
  if (d.norm() > 0.0) m = r.move_by(VecN(d));
  r.hold(std::max(0.0, end_s - r.now_s()));
  return m;
}

void FakeWorld::poll(double until_s, std::vector<robot::RssiReading>& out) { impl_->robot.poll(until_s, out); }

double FakeWorld::now_s() const { return impl_->robot.now_s(); }

Vec2 FakeWorld::odometry() const { return impl_->robot.odometry().head<2>(); }

FakeWorldTruth FakeWorld::truth() const {
  const robot::TrueState& t = impl_->robot.truth();
  return {t.position, t.path_length_m, t.packets_sent, t.packets_received, t.contacts, t.blocked_moves};
}

}  // namespace rftaxis::ros_bridge
