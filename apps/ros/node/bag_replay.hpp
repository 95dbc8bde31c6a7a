#pragma once
// Offline replay of a recorded run (librosbag): the `rssi` messages of a bag through the same
// conversion as rftaxis_ros (RssiConverter), and an RssiSource over the readings for the loop.
#include <cstdint>
#include <string>
#include <vector>

#include "rftaxis/robot/interfaces.hpp"
#include "rssi_input.hpp"

namespace rftaxis::ros_adapter {

struct BagRssi {
  std::vector<robot::RssiReading> readings;  ///< in the bag's (receipt) order, as the node accepts them
  std::uint64_t messages = 0;                ///< RssiMulti messages of the topic
  ros::Time first_receipt;                   ///< record time of the first one
};

/// Reads every wifi_sensor/RssiMulti message on `topic`, in the bag's order; a message's receipt
/// is its record time, or its stamp when that is later (a recorder that falls behind records late).
/// Throws rftaxis::Error when the bag cannot be read or holds no such topic.
BagRssi read_bag_rssi(const std::string& bag_file, const std::string& topic, RssiConverter& converter);

/// Readings in memory as an RssiSource: poll(until_s) hands out those stamped <= until_s, in order.
class ReplayRssiSource final : public robot::RssiSource {
 public:
  explicit ReplayRssiSource(std::vector<robot::RssiReading> readings) : readings_(std::move(readings)) {}
  void poll(double until_s, std::vector<robot::RssiReading>& out) override {
    while (next_ < readings_.size() && readings_[next_].time_s <= until_s) out.push_back(readings_[next_++]);
  }
  bool exhausted() const { return next_ == readings_.size(); }

 private:
  std::vector<robot::RssiReading> readings_;
  std::size_t next_ = 0;
};

}  // namespace rftaxis::ros_adapter
