#include "rssi_input.hpp"

#include <ros/console.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "rftaxis/core/error.hpp"
#include "taxis_bridge.hpp"

namespace rftaxis::ros_adapter {

RssiConverter::RssiConverter(std::map<std::string, std::uint32_t> mac_to_node, const RobotClock& clock,
                             double packet_period_s, double future_tolerance_s, RssiRange range)
    : mac_to_node_(std::move(mac_to_node)),
      clock_(clock),
      period_s_(packet_period_s),
      future_tolerance_s_(future_tolerance_s),
      range_(range) {}

std::optional<std::uint32_t> RssiConverter::node_of(const std::string& mac) {
  const auto seen = seen_.find(mac);
  if (seen != seen_.end()) return seen->second;
  std::optional<std::uint32_t> node;
  if (const auto canonical = ros_bridge::canonical_mac(mac)) {
    const auto it = mac_to_node_.find(*canonical);
    if (it != mac_to_node_.end()) node = it->second;
  }
  if (!node) new_unknown_.push_back(mac);
  if (seen_.size() < 4096) seen_.emplace(mac, node);  // bounded: a stream of random MACs stays cheap
  return node;
}

std::vector<std::string> RssiConverter::take_new_unknown() {
  std::vector<std::string> out;
  out.swap(new_unknown_);
  return out;
}

void RssiConverter::convert(const wifi_sensor::RssiMulti& msg, const ros::Time& received,
                            std::vector<robot::RssiReading>& out) {
  ++counts_.messages;
  if (msg.data.empty()) {
    ++counts_.dropped_empty;
    return;
  }
  const double received_s = clock_.to_robot_s(received);
  batch_.clear();
  for (const auto& entry : msg.data) {
    if (entry.rssi.empty()) {
      ++counts_.dropped_empty;
      continue;
    }
    const auto node = node_of(entry.their_mac_addr);
    if (!node) {
      counts_.dropped_unknown_mac += entry.rssi.size();
      continue;
    }
    const ros::Time stamp = !entry.header.stamp.isZero() ? entry.header.stamp
                            : !msg.header.stamp.isZero() ? msg.header.stamp
                                                         : received;
    const double last_s = clock_.to_robot_s(stamp);
    const std::size_t k = entry.rssi.size();
    for (std::size_t j = 0; j < k; ++j) {
      const double value = static_cast<double>(entry.rssi[j]);
      if (!std::isfinite(value)) {
        ++counts_.dropped_non_finite;
        continue;
      }
      if (!range_.contains(value)) {
        ++counts_.dropped_out_of_range;
        continue;
      }
      const double t = last_s - static_cast<double>(k - 1 - j) * period_s_;
      if (!std::isfinite(t) || t > received_s + future_tolerance_s_) {
        ++counts_.dropped_bad_stamp;
        continue;
      }
      batch_.push_back({t, *node, value});
    }
  }
  std::stable_sort(batch_.begin(), batch_.end(),
                   [](const robot::RssiReading& a, const robot::RssiReading& b) { return a.time_s < b.time_s; });
  for (const auto& r : batch_) {
    if (r.time_s < last_time_s_) {
      ++counts_.dropped_out_of_order;
      continue;
    }
    last_time_s_ = r.time_s;
    ++counts_.accepted;
    out.push_back(r);
  }
}

RosRssiSource::RosRssiSource(RssiConverter converter, const RobotClock& clock, double grace_s,
                             const std::atomic<bool>& stop, const std::string& log_csv)
    : converter_(std::move(converter)), clock_(clock), grace_s_(grace_s), stop_(stop) {
  if (!log_csv.empty()) {
    log_ = std::fopen(log_csv.c_str(), "w");
    if (log_ == nullptr) throw ConfigError("rftaxis_ros", 0, "~readings_log", "cannot write '" + log_csv + "'");
    // The origin of time_s (ROS time, sec.nsec), so that a replay can put readings on the same clock.
    std::fprintf(log_, "# origin %u.%09u\ntime_s,node,rssi_dbm\n", clock.origin().sec, clock.origin().nsec);
  }
}

RosRssiSource::~RosRssiSource() {
  if (log_ != nullptr) std::fclose(log_);
}

void RosRssiSource::on_message(const wifi_sensor::RssiMulti& msg) {
  const ros::Time received = ros::Time::now();
  std::lock_guard<std::mutex> lock(mutex_);
  const RssiCounts before = converter_.counts();
  scratch_.clear();
  converter_.convert(msg, received, scratch_);
  const RssiCounts& after = converter_.counts();
  for (const auto& mac : converter_.take_new_unknown())
    ROS_WARN("rssi: dropping readings of '%s': not one of ~target_macs", mac.c_str());
  if (after.dropped_non_finite > before.dropped_non_finite)
    ROS_WARN_THROTTLE(5.0, "rssi: dropped non-finite values (%lu so far)",
                      static_cast<unsigned long>(after.dropped_non_finite));
  if (after.dropped_out_of_range > before.dropped_out_of_range)
    ROS_WARN_THROTTLE(5.0, "rssi: dropped values outside ~rssi_min_dbm..~rssi_max_dbm (%lu so far)",
                      static_cast<unsigned long>(after.dropped_out_of_range));
  if (after.dropped_empty > before.dropped_empty)
    ROS_WARN_THROTTLE(5.0, "rssi: dropped empty messages or entries (%lu so far)",
                      static_cast<unsigned long>(after.dropped_empty));
  if (after.dropped_out_of_order > before.dropped_out_of_order)
    ROS_WARN_THROTTLE(5.0, "rssi: dropped readings stamped before the last one (%lu so far)",
                      static_cast<unsigned long>(after.dropped_out_of_order));
  if (after.dropped_bad_stamp > before.dropped_bad_stamp)
    ROS_WARN_THROTTLE(5.0, "rssi: dropped readings stamped in the future (%lu so far)",
                      static_cast<unsigned long>(after.dropped_bad_stamp));
  if (scratch_.empty()) return;
  for (const auto& r : scratch_) {
    queue_.push_back(r);
    if (log_ != nullptr) std::fprintf(log_, "%.17g,%u,%.17g\n", r.time_s, r.node, r.rssi_dbm);
  }
  if (log_ != nullptr) std::fflush(log_);
  latest_s_ = scratch_.back().time_s;
  last_rx_s_ = clock_.to_robot_s(received);
  arrived_.notify_all();
}

void RosRssiSource::poll(double until_s, std::vector<robot::RssiReading>& out) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!(latest_s_ > until_s) && clock_.now_s() < until_s + grace_s_) {
    if (stop_) throw Interrupted();
    arrived_.wait_for(lock, std::chrono::milliseconds(5));
  }
  while (!queue_.empty() && queue_.front().time_s <= until_s) {
    out.push_back(queue_.front());
    queue_.pop_front();
    ++delivered_;
  }
}

double RosRssiSource::last_accepted_rx_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_rx_s_;
}

RssiCounts RosRssiSource::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return converter_.counts();
}

std::uint64_t RosRssiSource::delivered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return delivered_;
}

}  // namespace rftaxis::ros_adapter
