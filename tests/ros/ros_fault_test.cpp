// Faults on a real rosmaster: rftaxis_fake_robot -> a relay in this test -> rftaxis_ros. The relay
// stops, shifts or spoils what the node receives at given simulated times (10x the wall clock):
//  - the RSSI stream stops: the robot holds (zero twist, it stands still) and resumes when it returns;
//  - odometry stops (the same) or jumps (the jump is removed: the run goes on and its estimate,
//    mapped through the jumped odometry, still lands on the node);
//  - NaN/inf RSSI, placeholder values (0, +127 dBm), unknown MACs, empty `data`, out-of-order stamps:
//    each dropped and counted exactly,
//    every good reading kept, the robot driving on, and never a move beyond the step guard.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>

#include "ros_graph.hpp"

namespace rftaxis::ros_test {
namespace {

constexpr double kOrigin = 1000.0;  // fake_robot's ~start_time_s
constexpr double kGuard_m = 5.5;    // the scenario's step guard (continuous: 5 m + 0.5 m)
const std::string kMac = "02:00:00:00:00:00";

double rel(const ros::Time& t) { return t.toSec() - kOrigin; }

// One graph per test: master, this node with the relay, and fake_robot.launch routed through it.
class FaultGraph {
 public:
  FaultGraph(const std::string& name, Watch::Relay relay, int episode = 2, int time_scale = 10) {
    dir_ = RFTAXIS_ROS_TEST_DIR "/" + name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    master_ = std::make_unique<Master>(dir_);
    initialised_ = init_test_node("rftaxis_fault_test");
    if (!initialised_) return;
    nh_ = std::make_unique<ros::NodeHandle>();
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
    watch_ = std::make_unique<Watch>(*nh_, std::move(relay));
    launch_ = launch_fake_robot({"episode:=" + std::to_string(episode), "time_scale:=" + std::to_string(time_scale),
                                 "fake_rssi:=fake/rssi", "fake_odom:=fake/odom", "wait_for_subscribers:=1",
                                 "exit_when_done:=false", "readings_log:=" + dir_ + "/readings.csv"},
                                dir_ + "/launch.log");
  }
  ~FaultGraph() {
    if (launch_) launch_->stop(15.0);
    watch_.reset();
    if (spinner_) spinner_->stop();
    if (initialised_) ros::shutdown();
  }
  bool initialised() const { return initialised_; }
  Watch& watch() { return *watch_; }
  /// Runs until simulated time origin + t_s (or the episode ends), at most wall_s.
  bool run_until(double t_s, double wall_s = 60.0) {
    return watch_->wait_for([&] { return watch_->sim_now() >= kOrigin + t_s || watch_->done(); }, wall_s);
  }
  /// Waits until the node's status shows `messages` rssi messages received.
  bool settle(double messages) {
    return watch_->wait_for([&] { return watch_->status_number("rssi_messages") >= messages; }, 10.0);
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  bool initialised_ = false;
  std::unique_ptr<Master> master_;
  std::unique_ptr<ros::NodeHandle> nh_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  std::unique_ptr<Watch> watch_;
  std::unique_ptr<Child> launch_;
};

Watch::Relay pass() {
  return {[](wifi_sensor::RssiMulti&, double, ros::Publisher&) { return true; },
          [](nav_msgs::Odometry&, double) { return true; }};
}

std::optional<Vec2> truth_at(const std::vector<Stamped2>& path, double t_s) {
  for (const auto& s : path)
    if (s.t - kOrigin >= t_s) return s.p;
  return std::nullopt;
}

double path_length(const std::vector<Stamped2>& path, double from_s, double to_s) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    if (path[i - 1].t - kOrigin >= from_s && path[i].t - kOrigin <= to_s) length += (path[i].p - path[i - 1].p).norm();
  return length;
}

// Counts of what the relay did, shared with its hooks.
struct Tally {
  std::atomic<long> relayed{0}, values{0}, injected{0}, injected_values{0};
};

// The node drove on and never moved beyond the step guard.
void expect_guarded(const Watch& w) {
  EXPECT_EQ(w.status_number("clipped"), 0.0) << w.status();
  EXPECT_GT(w.status_number("longest_move_m"), 0.0) << w.status();
  EXPECT_LE(w.status_number("longest_move_m"), kGuard_m) << w.status();
}

// A stream stops in [20, 30) s: after the node's timeout its commands are zero and the robot stands;
// once the stream is back it drives on.
void expect_hold_and_resume(FaultGraph& g, double timeout_s, const char* what) {
  ASSERT_TRUE(g.run_until(40.0)) << what;
  const auto commands = g.watch().commands();
  long zero = 0, moving_after = 0;
  for (const auto& c : commands) {
    const double t = c.t - kOrigin;
    const bool is_zero = c.vx == 0.0 && c.vy == 0.0 && c.wz == 0.0;
    if (t >= 20.0 + timeout_s + 0.3 && t < 30.0) {
      EXPECT_TRUE(is_zero) << what << ": a non-zero twist at " << t << " s while the stream is stopped";
      zero += is_zero ? 1 : 0;
    }
    if (t >= 30.5 && !is_zero) ++moving_after;
  }
  EXPECT_GT(zero, 100) << what << ": zero twists keep coming at the control rate";
  EXPECT_GT(moving_after, 50) << what << ": it resumes";
  const auto path = g.watch().truth_path();
  const auto still_from = truth_at(path, 20.0 + timeout_s + 0.4), still_to = truth_at(path, 29.9);
  ASSERT_TRUE(still_from && still_to);
  EXPECT_LT((*still_to - *still_from).norm(), 0.02) << what << ": the robot stands while it holds";
  EXPECT_GT(path_length(path, 30.0, 40.0), 2.0) << what << ": it drives on once the stream is back";
  bool waited = false;
  for (const auto& [t, s] : g.watch().statuses())
    if (t - kOrigin > 21.5 && t - kOrigin < 30.0 && s.find("state=waiting_for_inputs") != std::string::npos)
      waited = true;
  EXPECT_TRUE(waited) << what << ": ~status says it waits for its inputs";
  EXPECT_GE(g.watch().status_number("stale_waits"), 1.0);
  expect_guarded(g.watch());
}

TEST(RosFaults, RssiStreamStopsTheRobotHoldsAndResumes) {
  Watch::Relay relay = pass();
  relay.rssi = [](wifi_sensor::RssiMulti& m, double, ros::Publisher&) {
    const double t = rel(m.header.stamp);
    return t < 20.0 || t >= 30.0;
  };
  FaultGraph g("rssi_stops", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_hold_and_resume(g, 1.0, "rssi");  // ~rssi_timeout_s: max(1 s, 20 packet periods)
}

TEST(RosFaults, OdometryStopsTheRobotHoldsAndResumes) {
  Watch::Relay relay = pass();
  relay.odom = [](nav_msgs::Odometry& m, double) {
    const double t = rel(m.header.stamp);
    return t < 20.0 || t >= 30.0;
  };
  FaultGraph g("odom_stops", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_hold_and_resume(g, 0.5, "odometry");  // ~odom_timeout_s
}

TEST(RosFaults, OdometryJumpIsRemovedAndTheEstimateStillLands) {
  Watch::Relay relay = pass();
  relay.odom = [](nav_msgs::Odometry& m, double) {
    if (rel(m.header.stamp) >= 20.0) m.pose.pose.position.x += 4.0, m.pose.pose.position.y -= 3.0;  // a reset
    return true;
  };
  FaultGraph g("odom_jumps", relay, 5);  // a world the node finds quickly (e2e: 170-320 s)
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  ASSERT_TRUE(g.watch().wait_for([&] { return g.watch().done(); }, 90.0)) << "the episode did not end";
  g.watch().wait_for([&] { return !g.watch().status_field("termination").empty(); }, 5.0);
  EXPECT_EQ(g.watch().status_number("odom_jumps"), 1.0) << g.watch().status();
  expect_guarded(g.watch());
  // The estimate is published in the base's (jumped) odometry frame: mapped by the odometry this
  // test relayed, it must land on the node.
  const auto world = estimate_in_world(g.watch());
  const auto info = g.watch().info();
  ASSERT_TRUE(world && info.count("optimum_x"));
  const Vec2 optimum(std::stod(info.at("optimum_x")), std::stod(info.at("optimum_y")));
  EXPECT_LE((*world - optimum).norm(), std::stod(info.at("success_radius_m"))) << g.watch().status();
}

// Readings stop being relayed after 25 s, so that the counts settle.
bool window(const wifi_sensor::RssiMulti& m) {
  const double t = rel(m.header.stamp);
  return t >= 10.0 && t < 20.0;
}
bool relayed(const wifi_sensor::RssiMulti& m) { return rel(m.header.stamp) < 25.0; }

void count(Tally& tally, const wifi_sensor::RssiMulti& m) {
  ++tally.relayed;
  for (const auto& e : m.data) tally.values += static_cast<long>(e.rssi.size());
}

// The good readings all arrived, the spoilt ones were dropped under `counter`, the robot drove.
void expect_dropped_exactly(FaultGraph& g, const Tally& tally, const std::string& counter,
                            const std::atomic<long>& injected) {
  ASSERT_TRUE(g.run_until(27.0));
  const long expected = injected;
  ASSERT_TRUE(g.settle(static_cast<double>(tally.relayed + tally.injected))) << g.watch().status();
  ASSERT_GT(expected, 0);
  const Watch& w = g.watch();
  EXPECT_EQ(w.status_number(counter), static_cast<double>(expected)) << w.status();
  EXPECT_EQ(w.status_number("readings"), static_cast<double>(tally.values)) << w.status();
  for (const char* other :
       {"dropped_non_finite", "dropped_out_of_range", "dropped_unknown_mac", "dropped_empty", "dropped_out_of_order",
        "dropped_bad_stamp"})
    if (other != counter) {
      EXPECT_EQ(w.status_number(other), 0.0) << other << ": " << w.status();
    }
  EXPECT_GT(path_length(w.truth_path(), 10.0, 20.0), 3.0) << "the robot drives on through the bad messages";
  expect_guarded(w);
  // What the loop was given is finite, and as many as were accepted.
  std::ifstream log(g.dir() + "/readings.csv");
  std::string line;
  long rows = 0;
  while (std::getline(log, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    const double value = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_TRUE(std::isfinite(value)) << line;
    ++rows;
  }
  EXPECT_EQ(rows, tally.values);
}

TEST(RosFaults, NonFiniteRssiIsDroppedAndCounted) {
  auto tally = std::make_shared<Tally>();
  Watch::Relay relay = pass();
  relay.rssi = [tally](wifi_sensor::RssiMulti& m, double, ros::Publisher&) {
    if (!relayed(m)) return false;
    count(*tally, m);
    if (window(m) && !m.data.empty()) {
      wifi_sensor::Rssi bad = m.data.front();
      bad.rssi = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity()};
      m.data.push_back(bad);
      tally->injected_values += 3;
    }
    return true;
  };
  FaultGraph g("non_finite", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_dropped_exactly(g, *tally, "dropped_non_finite", tally->injected_values);
}

// Issue 26: drivers publish 0 or +127 dBm when they have no reading; below -120 dBm nothing decodes.
TEST(RosFaults, PlaceholderRssiOutsideTheRangeIsDroppedAndCounted) {
  auto tally = std::make_shared<Tally>();
  Watch::Relay relay = pass();
  relay.rssi = [tally](wifi_sensor::RssiMulti& m, double, ros::Publisher&) {
    if (!relayed(m)) return false;
    count(*tally, m);
    if (window(m) && !m.data.empty()) {
      wifi_sensor::Rssi bad = m.data.front();
      bad.rssi = {0.0F, 127.0F, -130.0F};
      m.data.push_back(bad);
      tally->injected_values += 3;
    }
    return true;
  };
  FaultGraph g("out_of_range", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_dropped_exactly(g, *tally, "dropped_out_of_range", tally->injected_values);
}

TEST(RosFaults, UnknownMacsAreDroppedAndCountedTheTargetsInAnyNotation) {
  auto tally = std::make_shared<Tally>();
  Watch::Relay relay = pass();
  relay.rssi = [tally](wifi_sensor::RssiMulti& m, double, ros::Publisher&) {
    if (!relayed(m)) return false;
    count(*tally, m);
    for (auto& e : m.data) e.their_mac_addr = "02-00-00-00-00-00";  // the target, written with dashes
    if (window(m) && !m.data.empty()) {
      wifi_sensor::Rssi other = m.data.front();
      other.their_mac_addr = "aa:bb:cc:dd:ee:ff";
      other.rssi = {-40.0F, -41.0F};
      wifi_sensor::Rssi malformed = other;
      malformed.their_mac_addr = "not-a-mac";
      malformed.rssi = {-42.0F};
      m.data.push_back(other);
      m.data.push_back(malformed);
      tally->injected_values += 3;
    }
    return true;
  };
  FaultGraph g("unknown_mac", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_dropped_exactly(g, *tally, "dropped_unknown_mac", tally->injected_values);
}

TEST(RosFaults, EmptyDataIsDroppedAndCounted) {
  auto tally = std::make_shared<Tally>();
  Watch::Relay relay = pass();
  relay.rssi = [tally](wifi_sensor::RssiMulti& m, double, ros::Publisher& out) {
    if (!relayed(m)) return false;
    count(*tally, m);
    if (window(m)) {
      out.publish(m);
      wifi_sensor::RssiMulti empty;
      empty.header = m.header;
      out.publish(empty);
      ++tally->injected;
      return false;  // already sent, before the empty one
    }
    return true;
  };
  FaultGraph g("empty_data", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_dropped_exactly(g, *tally, "dropped_empty", tally->injected);
}

TEST(RosFaults, OutOfOrderStampsAreDroppedAndCounted) {
  auto tally = std::make_shared<Tally>();
  auto recent = std::make_shared<std::deque<wifi_sensor::RssiMulti>>();
  Watch::Relay relay = pass();
  relay.rssi = [tally, recent](wifi_sensor::RssiMulti& m, double, ros::Publisher& out) {
    if (!relayed(m)) return false;
    count(*tally, m);
    recent->push_back(m);
    if (recent->size() > 60) recent->pop_front();  // 2 s of messages
    if (window(m) && tally->relayed % 5 == 0 && recent->size() == 60) {
      out.publish(m);
      const wifi_sensor::RssiMulti& old = recent->front();  // a late duplicate, stamped 2 s back
      out.publish(old);
      ++tally->injected;
      for (const auto& e : old.data) tally->injected_values += static_cast<long>(e.rssi.size());
      return false;
    }
    return true;
  };
  FaultGraph g("out_of_order", relay);
  if (!g.initialised()) GTEST_SKIP() << "one ROS test per process (run it through ctest)";
  expect_dropped_exactly(g, *tally, "dropped_out_of_order", tally->injected_values);
}

}  // namespace
}  // namespace rftaxis::ros_test
