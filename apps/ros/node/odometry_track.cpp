#include "odometry_track.hpp"

#include <algorithm>
#include <cmath>

namespace rftaxis::ros_adapter {

OdometryTrack::OdometryTrack(OdometryLimits limits) : limits_(limits) {}

Pose2 OdometryTrack::map(const Pose2& raw) const {
  const double c = std::cos(phi_), s = std::sin(phi_);
  return {c * raw.x - s * raw.y + t_.x(), s * raw.x + c * raw.y + t_.y(), wrap_angle(raw.yaw + phi_)};
}

OdometryTrack::Added OdometryTrack::add(double time_s, const Pose2& raw) {
  if (!(std::isfinite(time_s) && std::isfinite(raw.x) && std::isfinite(raw.y) && std::isfinite(raw.yaw))) {
    ++counts_.non_finite;
    return Added::kNonFinite;
  }
  if (!history_.empty() && time_s <= history_.back().time_s) {
    ++counts_.out_of_order;
    return Added::kOutOfOrder;
  }
  Added result = Added::kAccepted;
  if (!history_.empty()) {
    const double dt = time_s - history_.back().time_s;
    const double step = std::hypot(raw.x - last_raw_.x, raw.y - last_raw_.y);
    const double turn = std::abs(wrap_angle(raw.yaw - last_raw_.yaw));
    const bool moved_too_far = step > limits_.max_speed_mps * dt + limits_.jump_m;
    const bool turned_too_far = turn > limits_.max_turn_rate_radps * dt + limits_.jump_rad;
    if (moved_too_far || turned_too_far) {
      // Re-base: the new raw pose maps onto the previous loop pose (its heading too, if that jumped).
      const Pose2 previous = history_.back().loop;
      if (turned_too_far) phi_ = wrap_angle(previous.yaw - raw.yaw);
      const double c = std::cos(phi_), s = std::sin(phi_);
      t_ = previous.position() - Vec2(c * raw.x - s * raw.y, s * raw.x + c * raw.y);
      ++counts_.jumps;
      result = Added::kJump;
    }
  }
  last_raw_ = raw;
  history_.push_back({time_s, map(raw)});
  while (history_.size() > 2 && history_.front().time_s < time_s - limits_.history_s) history_.pop_front();
  ++counts_.accepted;
  return result;
}

Pose2 OdometryTrack::latest() const { return history_.empty() ? Pose2{} : history_.back().loop; }

Vec2 OdometryTrack::position_at(double time_s) const {
  if (history_.empty()) return Vec2::Zero();
  if (time_s <= history_.front().time_s) return history_.front().loop.position();
  if (time_s >= history_.back().time_s) return history_.back().loop.position();
  const auto after = std::lower_bound(history_.begin(), history_.end(), time_s,
                                      [](const Sample& s, double t) { return s.time_s < t; });
  const auto before = std::prev(after);
  const double f = (time_s - before->time_s) / (after->time_s - before->time_s);
  return before->loop.position() + f * (after->loop.position() - before->loop.position());
}

Vec2 OdometryTrack::to_raw(const Vec2& loop) const {
  const Vec2 p = loop - t_;
  const double c = std::cos(phi_), s = std::sin(phi_);
  return {c * p.x() + s * p.y(), -s * p.x() + c * p.y()};
}

}  // namespace rftaxis::ros_adapter
