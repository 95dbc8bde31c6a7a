#include "bag_replay.hpp"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "rftaxis/core/error.hpp"

namespace rftaxis::ros_adapter {

BagRssi read_bag_rssi(const std::string& bag_file, const std::string& topic, RssiConverter& converter) {
  BagRssi out;
  rosbag::Bag bag;
  try {
    bag.open(bag_file, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw Error("read_bag_rssi: " + bag_file + ": " + e.what());
  }
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{topic}));
  for (const rosbag::MessageInstance& m : view) {
    const wifi_sensor::RssiMulti::ConstPtr msg = m.instantiate<wifi_sensor::RssiMulti>();
    if (!msg) continue;  // another type on the topic
    // A recorder that falls behind (busy, or on a fast simulated clock) records late, never early:
    // the receipt is the later of the record time and the message's own stamp, so that the
    // converter's check for stamps from the future does not drop what the live node accepted.
    const ros::Time received = std::max(m.getTime(), msg->header.stamp);
    if (out.messages == 0) out.first_receipt = received;
    ++out.messages;
    converter.convert(*msg, received, out.readings);
  }
  if (out.messages == 0) throw Error("read_bag_rssi: " + bag_file + ": no wifi_sensor/RssiMulti on " + topic);
  return out;
}

}  // namespace rftaxis::ros_adapter
