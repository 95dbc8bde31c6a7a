#include "rftaxis/robot/simulated_robot.hpp"

#include <algorithm>
#include <cmath>

#include "rftaxis/core/error.hpp"

namespace rftaxis::robot {

void PlatformSpec::validate() const {
  if (!(speed_mps > 0.0 && std::isfinite(speed_mps))) throw Error("robot.speed_mps: must be > 0");
  if (!(motor_noise >= 0.0 && std::isfinite(motor_noise))) throw Error("robot.motor_noise: must be >= 0");
  if (!(hover_jitter_m >= 0.0 && std::isfinite(hover_jitter_m))) throw Error("robot.hover_jitter_m: must be >= 0");
  if (!(heading_noise_rad >= 0.0 && std::isfinite(heading_noise_rad)))
    throw Error("robot.heading_noise_rad: must be >= 0");
  if (dimensions != 2 && dimensions != 3) throw Error("robot: dimensions must be 2 or 3");
}

SimulatedRobot::SimulatedRobot(const radio::Channel& channel, const radio::MeasurementSpec& measurement,
                               PlatformSpec platform, const world::FloorPlan& floor, const Vec3& start,
                               std::uint64_t motor_seed, std::uint64_t sensor_seed)
    : channel_(&channel),
      floor_(&floor),
      receiver_(measurement),
      platform_(platform),
      motor_rng_(motor_seed),
      sensor_rng_(sensor_seed) {
  platform_.validate();
  truth_.position = start;
  if (platform_.dimensions == 2) truth_.position.z() = 0.0;
  if (floor.dimensions() != platform_.dimensions)
    throw Error("SimulatedRobot: the floor plan's dimension is not the robot's");
  if (!floor.free(truth_.position))
    throw Error("SimulatedRobot: the start is inside an obstacle (or within the robot's radius of one)");
  // Each node starts transmitting at a random phase of its packet period.
  const double period = receiver_.packet_interval_s();
  for (std::size_t i = 0; i < channel.node_count(); ++i) next_packet_s_.push_back(sensor_rng_.uniform() * period);
  append_knot();
}

void SimulatedRobot::append_knot() { path_.push_back({clock_s_, truth_.position, odometry_}); }

MoveResult SimulatedRobot::move_by(const VecN& displacement_m) {
  const Vec3 d = to_vec3(displacement_m);
  const double length = d.norm();
  if (!std::isfinite(length)) throw Error("SimulatedRobot::move_by: displacement is not finite");
  MoveResult result{displacement_m, false, VecN::Zero(platform_.dimensions)};
  if (length == 0.0) return result;
  Vec3 error = Vec3::Zero();
  const double sd = platform_.motor_noise * std::sqrt(length);
  for (int i = 0; i < platform_.dimensions; ++i) error[i] = sd * motor_rng_.normal();
  // The command as the base executes it in the world: turned by the heading it has lost.
  if (platform_.heading_noise_rad > 0.0)
    truth_.heading_error_rad += platform_.heading_noise_rad * std::sqrt(length) * motor_rng_.normal();
  const Vec3 executed = rotated_xy(d, truth_.heading_error_rad);
  const world::Contact contact = floor_->sweep(truth_.position, executed + error);
  const double f = contact.fraction;
  const Vec3 true_step = f * (executed + error);
  // The robot believes it moved the part of the command its wheels did before the contact stopped it.
  odometry_ += f * d;
  truth_.path_length_m += true_step.norm();
  truth_.position += true_step;
  clock_s_ += f * length / platform_.speed_mps;
  append_knot();
  const bool onset = contact.blocked && !in_contact_;
  if (onset) ++truth_.contacts;
  // A contact goes on until the robot is clear of every obstacle by more than kContactRelease_m
  // (beyond its radius): the motor noise of a slide lifts it off a wall by millimetres, which does
  // not end the contact; approaching a wall without touching it does not start one.
  const double release = floor_->radius_m() + kContactRelease_m;
  if (contact.blocked) {
    in_contact_ = true;
  } else if (in_contact_ && floor_->clearance_m(truth_.position, release) > release) {
    in_contact_ = false;
  }
  if (contact.blocked) {
    ++truth_.blocked_moves;
    result.blocked = true;
    result.displacement_m = f * displacement_m;
    // The bumper senses the contact in the robot's frame: in its odometry frame, turned back by -phi.
    result.contact_normal = from_vec3(rotated_xy(contact.normal, -truth_.heading_error_rad), platform_.dimensions);
    if (contact_observer_ && onset) contact_observer_(clock_s_, truth_.position);
  }
  if (observer_) observer_(clock_s_, truth_.position, odometry_);
  return result;
}

void SimulatedRobot::hold(double duration_s) {
  if (!(duration_s >= 0.0)) throw Error("SimulatedRobot::hold: duration must be >= 0");
  clock_s_ += duration_s;
  append_knot();
}

namespace {
// The path at time t, linear between the knots around it: the first knot i with t <= time_i and
// the one before. Queries are nearly always for the last control step (packets just heard), so
// the knot is sought backward from the newest, a few steps, then by bisection: O(1) amortised,
// O(log n) at worst. The knot found is the one a forward scan finds (times never decrease), so
// the result is bit-identical with it.
template <class Path, class Get>
Vec3 interpolate(const Path& path, double t, Get get) {
  if (t <= path.front().time_s) return get(path.front());
  if (!(t <= path.back().time_s)) return get(path.back());
  std::size_t i = path.size() - 1;  // path[i].time_s >= t; path[0].time_s < t
  for (int steps = 0; steps < 8 && i > 1 && path[i - 1].time_s >= t; ++steps) --i;
  if (i > 1 && path[i - 1].time_s >= t) {
    i = static_cast<std::size_t>(std::partition_point(path.begin() + 1, path.begin() + static_cast<std::ptrdiff_t>(i),
                                                      [t](const auto& k) { return k.time_s < t; }) -
                                 path.begin());
  }
  const auto& a = path[i - 1];
  const auto& b = path[i];
  const double span = b.time_s - a.time_s;
  const double w = span > 0 ? (t - a.time_s) / span : 1.0;
  return Vec3(get(a) + w * (get(b) - get(a)));
}
}  // namespace

Vec3 SimulatedRobot::true_position_at(double time_s) const {
  return interpolate(path_, time_s, [](const Knot& k) { return k.true_position; });
}

VecN SimulatedRobot::odometry_at(double time_s) const {
  return from_vec3(interpolate(path_, time_s, [](const Knot& k) { return k.odometry; }), platform_.dimensions);
}

void SimulatedRobot::forget_before(double time_s) {
  // Keep one knot at or before time_s so interpolation there still works.
  while (path_.size() > 2 && path_[1].time_s <= time_s) path_.pop_front();
}

void SimulatedRobot::poll(double until_s, std::vector<RssiReading>& out) {
  until_s = std::min(until_s, clock_s_);
  const double period = receiver_.packet_interval_s();
  // Merge the nodes' packet trains in time order.
  for (;;) {
    std::size_t node = 0;
    for (std::size_t i = 1; i < next_packet_s_.size(); ++i)
      if (next_packet_s_[i] < next_packet_s_[node]) node = i;
    if (next_packet_s_.empty() || next_packet_s_[node] > until_s) break;
    const double t = next_packet_s_[node];
    next_packet_s_[node] += period;
    Vec3 antenna = true_position_at(t);
    if (platform_.flying && platform_.hover_jitter_m > 0.0)
      for (int i = 0; i < platform_.dimensions; ++i) antenna[i] += platform_.hover_jitter_m * sensor_rng_.normal();
    ++truth_.packets_sent;
    // A lost packet's field is never observed: it is not computed (the draws are those of read_dbm).
    const radio::Receiver::PacketDraw draw = receiver_.draw(sensor_rng_);
    if (draw.dropped) continue;
    const auto reading = receiver_.reading(channel_->received_dbm(node, antenna), draw);
    if (!reading) continue;
    ++truth_.packets_received;
    out.push_back({t, static_cast<std::uint32_t>(node), *reading});
    if (packet_observer_) packet_observer_(out.back(), antenna);
  }
  polled_until_s_ = std::max(polled_until_s_, until_s);
  // Odometry may be asked for the times of these packets; keep a few seconds of history.
  forget_before(polled_until_s_ - 60.0);
}

}  // namespace rftaxis::robot
