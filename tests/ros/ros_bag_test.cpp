// The recorded end-to-end run (ros_e2e_test, episode 0: `rosbag record` of /rssi and more) read
// back with librosbag: its rssi messages are exactly those published, converted they are exactly
// the readings rftaxis_ros accepted, and replayed offline through the loop (a scripted drive, the
// bag as RssiSource) the loop hears the same readings in the same order.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bag_replay.hpp"
#include "rftaxis/robot/scripted_drive.hpp"
#include "rssi_input.hpp"
#include "taxis_bridge.hpp"

namespace rftaxis::ros_adapter {
namespace {

const std::string kDir = RFTAXIS_ROS_TEST_DIR "/e2e";
const std::string kBag = kDir + "/episode0.bag";

std::vector<std::string> rows(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string format(const robot::RssiReading& r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%u,%.17g", r.time_s, r.node, r.rssi_dbm);
  return buf;
}

// The node's log: its origin and its readings, formatted as it wrote them.
ros::Time node_origin(const std::vector<std::string>& log) {
  unsigned sec = 0, nsec = 0;
  EXPECT_EQ(std::sscanf(log.at(0).c_str(), "# origin %u.%u", &sec, &nsec), 2) << log.at(0);
  return ros::Time(sec, nsec);
}

class BagReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kBag)) GTEST_FAIL() << kBag << " is missing: ros_e2e_test records it";
  }
};

TEST_F(BagReplay, TheBagHoldsExactlyTheRssiMessagesThatWerePublished) {
  rosbag::Bag bag(kBag, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(std::vector<std::string>{"/rssi"}));
  std::vector<std::string> from_bag;
  std::size_t message = 0;
  for (const rosbag::MessageInstance& m : view) {
    const auto msg = m.instantiate<wifi_sensor::RssiMulti>();
    ASSERT_TRUE(msg);
    EXPECT_EQ(m.getMD5Sum(), "9fe5e8bbd2d30861ca7713c7ed1022e3");
    for (const auto& e : msg->data) {
      std::ostringstream row;
      row << message << ',' << e.header.stamp.sec << ',' << e.header.stamp.nsec << ',' << e.their_mac_addr << ',';
      for (std::size_t j = 0; j < e.rssi.size(); ++j) {
        char v[32];
        std::snprintf(v, sizeof v, "%.9g", static_cast<double>(e.rssi[j]));
        row << (j ? ";" : "") << v;
      }
      from_bag.push_back(row.str());
    }
    ++message;
  }
  auto published = rows(kDir + "/episode0_published.csv");
  ASSERT_FALSE(published.empty());
  published.erase(published.begin());  // header
  ASSERT_GT(published.size(), 1000U);
  // The recorder and the test both listened before the clock started and until the fake robot
  // stopped; the recorder was stopped last.
  const std::size_t common = std::min(published.size(), from_bag.size());
  EXPECT_EQ(from_bag.size(), published.size());
  for (std::size_t i = 0; i < common; ++i) ASSERT_EQ(from_bag[i], published[i]) << "row " << i;
}

TEST_F(BagReplay, ConvertedItGivesTheReadingsTheNodeAccepted) {
  const auto log = rows(kDir + "/episode0_readings.csv");
  ASSERT_GT(log.size(), 1002U);
  const RobotClock clock(node_origin(log));
  RssiConverter converter({{"02:00:00:00:00:00", 0}}, clock, 1.0 / 30.0);
  const BagRssi bag = read_bag_rssi(kBag, "/rssi", converter);
  EXPECT_EQ(converter.counts().dropped(), 0U);
  const std::size_t accepted = log.size() - 2;  // origin and header lines
  // The node logged until it was stopped, with the fake robot; the recorder outlived both.
  EXPECT_LE(accepted, bag.readings.size());
  EXPECT_GE(accepted + 60, bag.readings.size());
  const std::size_t common = std::min(accepted, bag.readings.size());
  EXPECT_GT(common, 1000U);
  for (std::size_t i = 0; i < common; ++i) ASSERT_EQ(format(bag.readings[i]), log[i + 2]) << "reading " << i;
}

TEST_F(BagReplay, ReplayedThroughTheLoopOfflineItHearsThePublishedReadings) {
  const auto log = rows(kDir + "/episode0_readings.csv");
  ASSERT_GT(log.size(), 1002U);
  const RobotClock clock(node_origin(log));
  RssiConverter converter({{"02:00:00:00:00:00", 0}}, clock, 1.0 / 30.0);
  const BagRssi bag = read_bag_rssi(kBag, "/rssi", converter);
  ReplayRssiSource source(bag.readings);
  ros_bridge::TaxisLoop loop(RFTAXIS_SOURCE_DIR "/examples/ros/office.yaml");
  robot::ScriptedDriveOptions o;
  o.speed_mps = loop.settings().speed_mps;
  robot::ScriptedDrive drive(o);
  std::vector<robot::RssiReading> heard;
  ros_bridge::LoopObserver observer;
  observer.on_reading = [&](const robot::RssiReading& r, const VecN&) { heard.push_back(r); };
  const ros_bridge::LoopReport report = loop.run(drive, source, loop.settings().seed, observer);
  std::printf("offline: %s after %.1f s, %zu of %zu readings heard\n", report.termination.c_str(), report.time_s,
              heard.size(), bag.readings.size());
  ASSERT_GT(heard.size(), 1000U);
  ASSERT_LE(heard.size(), bag.readings.size());
  for (std::size_t i = 0; i < heard.size(); ++i)
    ASSERT_EQ(format(heard[i]), format(bag.readings[i])) << "reading " << i;
  // It heard every reading up to where it stopped.
  std::size_t until = 0;
  while (until < bag.readings.size() && bag.readings[until].time_s <= report.time_s) ++until;
  EXPECT_EQ(heard.size(), until);
}

}  // namespace
}  // namespace rftaxis::ros_adapter
