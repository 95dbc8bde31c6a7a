#include "rftaxis/robot/scripted_drive.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <thread>

#include "rftaxis/core/error.hpp"

namespace rftaxis::robot {

void ScriptedDriveOptions::validate() const {
  if (!(speed_mps > 0.0 && std::isfinite(speed_mps)))
    throw Error("scripted_drive.speed_mps: must be > 0, got " + std::to_string(speed_mps));
  if (dimensions != 2 && dimensions != 3)
    throw Error("scripted_drive.dimensions: must be 2 or 3, got " + std::to_string(dimensions));
  if (!(history_s > 0.0))
    throw Error("scripted_drive.history_s: must be > 0, got " + std::to_string(history_s));
}

ScriptedDrive::ScriptedDrive(ScriptedDriveOptions options, const VecN& start) : options_(options) {
  options_.validate();
  if (start.size() == 0) {
    odometry_ = VecN::Zero(options_.dimensions);
  } else if (start.size() == options_.dimensions && start.allFinite()) {
    odometry_ = start;
  } else {
    throw Error("ScriptedDrive: start must be finite and of dimension " + std::to_string(options_.dimensions));
  }
  path_.push_back({now_s(), odometry_});
}

double ScriptedDrive::now_s() const { return options_.clock != nullptr ? options_.clock->now_s() : clock_s_; }

MoveResult ScriptedDrive::move_by(const VecN& displacement_m) {
  if (displacement_m.size() != options_.dimensions)
    throw Error("ScriptedDrive::move_by: displacement has dimension " + std::to_string(displacement_m.size()) +
                ", the drive " + std::to_string(options_.dimensions));
  if (!displacement_m.allFinite()) throw Error("ScriptedDrive::move_by: displacement is not finite");
  const double length = displacement_m.norm();
  const MoveResult done{displacement_m, false, VecN::Zero(options_.dimensions)};
  if (length == 0.0) return done;  // as the simulator: nothing to do, no time passes
  ++moves_;
  distance_m_ += length;
  execute(DriveCommand::Kind::kMove, displacement_m, length / options_.speed_mps);
  return done;
}

void ScriptedDrive::hold(double duration_s) {
  if (!(duration_s >= 0.0 && std::isfinite(duration_s)))
    throw Error("ScriptedDrive::hold: duration must be >= 0, got " + std::to_string(duration_s));
  ++holds_;
  execute(DriveCommand::Kind::kHold, VecN::Zero(options_.dimensions), duration_s);
}

void ScriptedDrive::execute(DriveCommand::Kind kind, const VecN& displacement_m, double duration_s) {
  double start_s = clock_s_, end_s = clock_s_ + duration_s;
  if (options_.clock != nullptr) {
    // Real time: the robot stood still since the last command ended (the loop was computing), so
    // a knot at the start keeps odometry_at constant over that gap.
    start_s = options_.clock->now_s();
    if (start_s > path_.back().time_s) path_.push_back({start_s, odometry_});
    std::this_thread::sleep_until(options_.clock->steady_at(start_s + duration_s));
    end_s = options_.clock->now_s();
  }
  clock_s_ = end_s;
  odometry_ += displacement_m;
  path_.push_back({end_s, odometry_});
  // Forget what lies further back than history_s, keeping one knot at or before that time so
  // interpolation there still works.
  while (path_.size() > 2 && path_[1].time_s <= end_s - options_.history_s) path_.pop_front();
  if (observer_) observer_({kind, start_s, end_s, displacement_m, odometry_});
}

VecN ScriptedDrive::odometry_at(double time_s) const {
  // Knot times never decrease; the first knot later than time_s ends the segment to interpolate.
  const auto b = std::upper_bound(path_.begin(), path_.end(), time_s,
                                  [](double t, const Knot& k) { return t < k.time_s; });
  if (b == path_.begin()) return path_.front().odometry;
  if (b == path_.end()) return path_.back().odometry;
  const Knot& a = *std::prev(b);
  const double w = (time_s - a.time_s) / (b->time_s - a.time_s);  // b->time_s > time_s >= a.time_s
  return VecN(a.odometry + w * (b->odometry - a.odometry));
}

}  // namespace rftaxis::robot
