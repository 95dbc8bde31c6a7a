#pragma once
// What the robot optimises, composed from per-node readings only (the robot hears each node's
// packets and nothing else).
//  - seek NODE:   maximise f(x) = RSSI of that node [dBm].
//  - bridge A, B: minimise g(x) = |f1 - f2| - |f1 + f2| with f_i = max(0, RSSI_i - sensitivity)
//    [dB above the receiver's sensitivity floor]. On this non-negative scale g = -2 min(f1, f2):
//    the minimum is on the line of equal signal, at the point where that (equal) signal is
//    largest — a relay placed there maximises its weaker link. The floor is the natural zero:
//    below it there is no link at all, and dB are only defined up to such an offset.
#include <cstdint>
#include <span>
#include <variant>
#include <vector>

#include "rftaxis/optim/probe.hpp"
#include "rftaxis/optim/sense.hpp"
#include "rftaxis/radio/channel.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/world/floor_plan.hpp"

namespace rftaxis::seek {

struct SeekObjective {
  std::uint32_t node = 0;
};
struct BridgeObjective {
  std::uint32_t a = 0, b = 1;
  double floor_dbm = -95.0;  ///< receiver sensitivity: zero of the non-negative scale
};
using Objective = std::variant<SeekObjective, BridgeObjective>;

optim::Sense sense(const Objective& objective);

/// Objective value from one reading of each node involved (seek: f; bridge: g).
double combine(const Objective& objective, double f_a_dbm, double f_b_dbm);

/// Objective observations from the readings heard on one probe leg, in time order. Seek: one per
/// packet of the node. Bridge: one per packet of A paired with the nearest-in-time packet of B
/// (within max_pair_gap_s), at the mean of the two times. `offset_at(t)` gives the odometry
/// position relative to the iterate.
template <class OffsetAt>
void append_observations(const Objective& objective, std::span<const robot::RssiReading> readings, int leg,
                         double max_pair_gap_s, OffsetAt offset_at, std::vector<optim::Observation>& out);
/// The same observations as (time, value) to `emit(t, value)`, without storing them.
template <class Emit>
void for_each_observation(const Objective& objective, std::span<const robot::RssiReading> readings,
                          double max_pair_gap_s, Emit emit);

/// The objective on the large-scale field (path loss, walls, shadowing; no fading).
double large_scale_value(const Objective& objective, const radio::Channel& channel, const Vec3& x);

/// The optimum on the large-scale field inside the bounds: the node's position for seek; for
/// bridge a grid search at `resolution_m` refined by a local pattern search.
Vec3 large_scale_optimum(const Objective& objective, const radio::Channel& channel, const Vec3& bounds_min,
                         const Vec3& bounds_max, int dims, double resolution_m = 0.1);

/// Where a perfect local taxis ends: steepest ascent (descent for bridge) of the large-scale field
/// (no fading, no noise) from `start` in steps of `step_m` along the central-difference gradient,
/// met by the floor plan as the robot is (a step stopped by contact slides on along the obstacle;
/// the bounds are obstacles), until it stalls at a peak (no gain in 40 steps), the gradient vanishes
/// (a flat top), it comes within `stop_within_m` of `target`, or it travels `max_path_m`. A start
/// from which this does not reach the optimum lies in the basin of a local peak (shadowing, or a
/// wall the gradient presses it against): no gradient method gets out of it without exploring.
/// The path it takes to get within `stop_within_m` of the target is the reach path of an ideal
/// gradient follower: a reference for the reach ratio of any real one.
struct Ascent {
  Vec3 end = Vec3::Zero();  ///< where it stopped (its best point)
  double path_m = 0.0;      ///< path travelled until it stopped
  bool reached = false;     ///< it came within stop_within_m of the target
};
Ascent large_scale_ascent(const Objective& objective, const radio::Channel& channel, const Vec3& start,
                          const world::FloorPlan& floor, const Vec3& target, double stop_within_m, double step_m = 0.05,
                          double max_path_m = 300.0);

// ---- implementation of the templates ----
template <class Emit>
void for_each_observation(const Objective& objective, std::span<const robot::RssiReading> readings,
                          double max_pair_gap_s, Emit emit) {
  if (const auto* s = std::get_if<SeekObjective>(&objective)) {
    for (const auto& r : readings)
      if (r.node == s->node) emit(r.time_s, r.rssi_dbm);
    return;
  }
  const auto& b = std::get<BridgeObjective>(objective);
  std::size_t j = 0;
  std::vector<const robot::RssiReading*> partners;
  for (const auto& r : readings)
    if (r.node == b.b) partners.push_back(&r);
  for (const auto& r : readings) {
    if (r.node != b.a || partners.empty()) continue;
    while (j + 1 < partners.size() && partners[j + 1]->time_s <= r.time_s) ++j;
    const robot::RssiReading* best = partners[j];
    if (j + 1 < partners.size() && std::abs(partners[j + 1]->time_s - r.time_s) < std::abs(best->time_s - r.time_s))
      best = partners[j + 1];
    if (std::abs(best->time_s - r.time_s) > max_pair_gap_s) continue;
    emit(0.5 * (r.time_s + best->time_s), combine(objective, r.rssi_dbm, best->rssi_dbm));
  }
}

template <class OffsetAt>
void append_observations(const Objective& objective, std::span<const robot::RssiReading> readings, int leg,
                         double max_pair_gap_s, OffsetAt offset_at, std::vector<optim::Observation>& out) {
  for_each_observation(objective, readings, max_pair_gap_s, [&](double t, double value) {
    out.push_back({leg, offset_at(t), value});
  });
}

}  // namespace rftaxis::seek
