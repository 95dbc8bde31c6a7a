// The ROS adapter's parts without a master: the generated messages, the RSSI conversion and its
// drops, ~target_macs, the odometry track and its jumps, the velocity controller on a simulated
// base, the partial scenario, and the whole loop offline on the fake world through the controller.
#include <gtest/gtest.h>
#include <ros/message_traits.h>
#include <wifi_sensor/Rssi.h>
#include <wifi_sensor/RssiMulti.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "fake_world.hpp"
#include "node_config.hpp"
#include "node_params.hpp"
#include "odometry_track.hpp"
#include "rftaxis/core/error.hpp"
#include "rssi_input.hpp"
#include "taxis_bridge.hpp"
#include "velocity_control.hpp"

namespace rftaxis::ros_adapter {
namespace {

const std::string kOffice = RFTAXIS_SOURCE_DIR "/examples/ros/office.yaml";
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Messages, Md5SumsAreTheOriginalWifiSensorPackages) {
  EXPECT_STREQ(ros::message_traits::MD5Sum<wifi_sensor::Rssi>::value(), "6fc3d3f9b31224e0273b9f6b1271179f");
  EXPECT_STREQ(ros::message_traits::MD5Sum<wifi_sensor::RssiMulti>::value(), "9fe5e8bbd2d30861ca7713c7ed1022e3");
  EXPECT_STREQ(ros::message_traits::DataType<wifi_sensor::Rssi>::value(), "wifi_sensor/Rssi");
  EXPECT_STREQ(ros::message_traits::DataType<wifi_sensor::RssiMulti>::value(), "wifi_sensor/RssiMulti");
}

// ---- RSSI conversion ----

wifi_sensor::Rssi entry(const std::string& mac, double stamp_s, std::vector<float> values) {
  wifi_sensor::Rssi e;
  e.header.stamp = ros::Time(stamp_s);
  e.my_mac_addr = "02:00:00:00:01:00";
  e.their_mac_addr = mac;
  e.rssi = std::move(values);
  return e;
}

wifi_sensor::RssiMulti message(double stamp_s, std::vector<wifi_sensor::Rssi> data) {
  wifi_sensor::RssiMulti m;
  m.header.stamp = ros::Time(stamp_s);
  m.data = std::move(data);
  return m;
}

struct ConverterTest : ::testing::Test {
  RobotClock clock{ros::Time(1000.0)};
  RssiConverter converter{{{"0a:1b:2c:3d:4e:5f", 0}, {"02:00:00:00:00:01", 1}}, clock, 1.0 / 30.0};
  std::vector<robot::RssiReading> out;
  void convert(const wifi_sensor::RssiMulti& m, double received_s = 1e9) {
    converter.convert(m, ros::Time(received_s < 1e8 ? received_s : m.header.stamp.toSec() + 0.01), out);
  }
};

TEST_F(ConverterTest, ReadingsAreOnTheRobotClockWithTheirNode) {
  convert(
      message(1010.5, {entry("0a:1b:2c:3d:4e:5f", 1010.25, {-60.0F}), entry("02:00:00:00:00:01", 1010.5, {-70.0F})}));
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].time_s, 10.25, 1e-9);
  EXPECT_EQ(out[0].node, 0U);
  EXPECT_EQ(out[0].rssi_dbm, -60.0);
  EXPECT_EQ(out[1].node, 1U);
  EXPECT_EQ(converter.counts().accepted, 2U);
}

TEST_F(ConverterTest, MacsMatchInEitherCaseWithColonsOrDashes) {
  convert(message(1001, {entry("0A-1B-2C-3D-4E-5F", 1001, {-50.0F}), entry("0a:1B:2c:3D:4e:5F", 1001, {-51.0F})}));
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].node, 0U);
  EXPECT_EQ(out[1].node, 0U);
}

TEST_F(ConverterTest, SeveralValuesArrivedOnePacketPeriodApartEndingAtTheStamp) {
  convert(message(1002, {entry("0a:1b:2c:3d:4e:5f", 1002, {-50.0F, -51.0F, -52.0F})}));
  ASSERT_EQ(out.size(), 3U);
  EXPECT_NEAR(out[0].time_s, 2.0 - 2.0 / 30.0, 1e-9);
  EXPECT_NEAR(out[1].time_s, 2.0 - 1.0 / 30.0, 1e-9);
  EXPECT_NEAR(out[2].time_s, 2.0, 1e-9);
}

TEST_F(ConverterTest, UnstampedEntriesTakeTheMessageStampThenTheReceipt) {
  auto e = entry("0a:1b:2c:3d:4e:5f", 0, {-50.0F});
  e.header.stamp = ros::Time();
  convert(message(1003, {e}));
  wifi_sensor::RssiMulti bare = message(0, {e});
  bare.header.stamp = ros::Time();
  convert(bare, 1004.0);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_NEAR(out[0].time_s, 3.0, 1e-9);
  EXPECT_NEAR(out[1].time_s, 4.0, 1e-9);
}

TEST_F(ConverterTest, NonFiniteValuesAreDroppedAndCounted) {
  convert(message(1005, {entry("0a:1b:2c:3d:4e:5f", 1005,
                               {static_cast<float>(kNan), std::numeric_limits<float>::infinity(),
                                -std::numeric_limits<float>::infinity(), -55.0F})}));
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].rssi_dbm, -55.0);
  EXPECT_EQ(converter.counts().dropped_non_finite, 3U);
}

TEST_F(ConverterTest, UnknownAndMalformedMacsAreDroppedAndCounted) {
  convert(message(1006, {entry("aa:bb:cc:dd:ee:ff", 1006, {-40.0F, -41.0F}), entry("not a mac", 1006, {-42.0F}),
                         entry("0a:1b:2c:3d:4e:5f", 1006, {-60.0F})}));
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(converter.counts().dropped_unknown_mac, 3U);
  const auto unknown = converter.take_new_unknown();
  EXPECT_EQ(unknown.size(), 2U);  // each logged once
  convert(message(1007, {entry("aa:bb:cc:dd:ee:ff", 1007, {-40.0F})}));
  EXPECT_TRUE(converter.take_new_unknown().empty());
}

TEST_F(ConverterTest, EmptyDataAndEmptyEntriesAreDroppedAndCounted) {
  convert(message(1008, {}));
  convert(message(1008.1, {entry("0a:1b:2c:3d:4e:5f", 1008.1, {})}));
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(converter.counts().dropped_empty, 2U);
  EXPECT_EQ(converter.counts().messages, 2U);
}

TEST_F(ConverterTest, OutOfOrderStampsAreDroppedWithinAndAcrossMessages) {
  // Within one message the entries are put in time order first.
  convert(message(1009, {entry("0a:1b:2c:3d:4e:5f", 1009.0, {-60.0F}), entry("02:00:00:00:00:01", 1008.9, {-61.0F})}));
  ASSERT_EQ(out.size(), 2U);
  EXPECT_LT(out[0].time_s, out[1].time_s);
  convert(message(1008.5, {entry("0a:1b:2c:3d:4e:5f", 1008.5, {-62.0F, -63.0F})}));
  EXPECT_EQ(out.size(), 2U);
  EXPECT_EQ(converter.counts().dropped_out_of_order, 2U);
  convert(message(1009.1, {entry("0a:1b:2c:3d:4e:5f", 1009.1, {-64.0F})}));
  EXPECT_EQ(out.size(), 3U);
}

TEST_F(ConverterTest, StampsFarAfterTheirReceiptAreDropped) {
  convert(message(1100, {entry("0a:1b:2c:3d:4e:5f", 1100, {-60.0F})}), 1010.0);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(converter.counts().dropped_bad_stamp, 1U);
  // ...and do not block the later, well-stamped ones.
  convert(message(1010.5, {entry("0a:1b:2c:3d:4e:5f", 1010.5, {-60.0F})}));
  EXPECT_EQ(out.size(), 1U);
}

TEST_F(ConverterTest, ValuesOutsideTheStatedRangeAreDroppedAndCounted) {
  // Drivers publish 0 and +127 when they have no reading; -130 is below any receiver's floor.
  convert(message(1011, {entry("0a:1b:2c:3d:4e:5f", 1011, {0.0F, 127.0F, -130.0F, -60.0F, -120.0F, -1.0F})}));
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[0].rssi_dbm, -60.0);
  EXPECT_EQ(out[1].rssi_dbm, -120.0);  // the bounds are in the range
  EXPECT_EQ(out[2].rssi_dbm, -1.0);
  EXPECT_EQ(converter.counts().dropped_out_of_range, 3U);
  EXPECT_EQ(converter.counts().dropped(), 3U);
  // A stated range of its own.
  RssiConverter wide({{"0a:1b:2c:3d:4e:5f", 0}}, clock, 1.0 / 30.0, 1.0, RssiRange{-200.0, 50.0});
  std::vector<robot::RssiReading> got;
  wide.convert(message(1012, {entry("0a:1b:2c:3d:4e:5f", 1012, {0.0F, 127.0F})}), ros::Time(1012.01), got);
  EXPECT_EQ(got.size(), 1U);
  EXPECT_EQ(wide.counts().dropped_out_of_range, 1U);
}

// ---- typed parameters (node_params.hpp) ----

// The ConfigError of `f`, whose message must hold "~NAME: " + `reason`.
template <typename F>
void expect_param_error(F f, const std::string& name, const std::string& reason) {
  try {
    f();
    ADD_FAILURE() << "no error for ~" << name << ": " << reason;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "~" + name);
    EXPECT_NE(std::string(e.what()).find("~" + name + ": " + reason), std::string::npos) << e.what();
  }
}

TEST(Params, AWrongTypeIsAnErrorNamingTheParameterAndTheValue) {
  using V = XmlRpc::XmlRpcValue;
  const std::string node = "rftaxis_ros";
  expect_param_error([&] { param_positive(V(std::string("0.3")), node, "max_speed_mps"); }, "max_speed_mps",
                     "must be a number, got a string '0.3'");
  expect_param_error([&] { param_number(V(true), node, "start_yaw"); }, "start_yaw", "must be a number, got a boolean true");
  expect_param_error([&] { param_bool(V(std::string("true")), node, "holonomic"); }, "holonomic",
                     "must be true or false, got a string 'true'");
  expect_param_error([&] { param_bool(V(1), node, "reverse"); }, "reverse", "must be true or false, got the integer 1");
  expect_param_error([&] { param_string(V(3), node, "drive"); }, "drive", "must be a string, got the integer 3");
  expect_param_error([&] { param_int(V(1.5), node, "wait_for_subscribers", 0); }, "wait_for_subscribers",
                     "must be an integer, got the number 1.5");
  V list;
  list[0] = 1;
  expect_param_error([&] { param_number(list, node, "step_s"); }, "step_s", "must be a number, got a list");
  // The right types are read as they are; an int is a number.
  EXPECT_EQ(param_positive(V(0.3), node, "max_speed_mps"), 0.3);
  EXPECT_EQ(param_positive(V(2), node, "max_speed_mps"), 2.0);
  EXPECT_FALSE(param_bool(V(false), node, "holonomic"));
  EXPECT_EQ(param_string(V(std::string("move_base")), node, "drive"), "move_base");
  EXPECT_EQ(param_int(V(3), node, "wait_for_subscribers", 0), 3);
}

TEST(Params, OutOfRangeIsAnErrorNamingTheValue) {
  using V = XmlRpc::XmlRpcValue;
  const std::string node = "rftaxis_fake_robot";
  expect_param_error([&] { param_positive(V(-1.0), node, "step_s"); }, "step_s", "must be > 0, got -1");
  expect_param_error([&] { param_positive(V(0), node, "step_s"); }, "step_s", "must be > 0, got 0");
  expect_param_error([&] { param_non_negative(V(-0.5), node, "lockstep_s"); }, "lockstep_s", "must be >= 0, got -0.5");
  expect_param_error([&] { param_number(V(std::numeric_limits<double>::infinity()), node, "start_yaw"); }, "start_yaw",
                     "must be finite");
  expect_param_error([&] { param_int(V(-1), node, "wait_for_subscribers", 0); }, "wait_for_subscribers",
                     "must be >= 0, got -1");
  EXPECT_EQ(param_non_negative(V(0.0), node, "lockstep_s"), 0.0);
}

TEST(Params, TheSeedIsReadAs64Bits) {
  using V = XmlRpc::XmlRpcValue;
  const std::string node = "rftaxis_ros";
  EXPECT_EQ(param_uint64(V(7), node, "seed"), 7U);
  EXPECT_EQ(param_uint64(V(std::string("18446744073709551615")), node, "seed"), 18446744073709551615ULL);
  EXPECT_EQ(param_uint64(V(std::string("4294967296")), node, "seed"), 4294967296ULL);
  EXPECT_EQ(param_uint64(V(3000000000.0), node, "seed"), 3000000000ULL);  // roscpp's `_seed:=3000000000`
  expect_param_error([&] { param_uint64(V(-1), node, "seed"); }, "seed", "must be >= 0, got -1");
  expect_param_error([&] { param_uint64(V(std::string("-1")), node, "seed"); }, "seed", "must be an integer in [0, ");
  expect_param_error([&] { param_uint64(V(std::string("18446744073709551616")), node, "seed"); }, "seed",
                     "must be an integer in [0, 18446744073709551615]");
  expect_param_error([&] { param_uint64(V(std::string("12x")), node, "seed"); }, "seed", "must be an integer in [0, ");
  expect_param_error([&] { param_uint64(V(1.5), node, "seed"); }, "seed", "must be an integer in [0, 2^53]");
  expect_param_error([&] { param_uint64(V(1e19), node, "seed"); }, "seed", "must be an integer in [0, 2^53]");
  expect_param_error([&] { param_uint64(V(true), node, "seed"); }, "seed", "must be an integer >= 0");
}

// ---- ~target_macs ----

ros_bridge::TaxisSettings two_nodes() {
  ros_bridge::TaxisSettings s;
  s.node_names = {"target", "relay"};
  s.objective_nodes = {"target"};
  return s;
}

TEST(TargetMacs, MappingListAndStringForms) {
  XmlRpc::XmlRpcValue map;
  map["relay"] = std::string("02-00-00-00-00-01");
  map["target"] = std::string("0A:1B:2C:3D:4E:5F");
  auto m = parse_target_macs(map, two_nodes());
  EXPECT_EQ(m.at("0a:1b:2c:3d:4e:5f"), 0U);
  EXPECT_EQ(m.at("02:00:00:00:00:01"), 1U);
  XmlRpc::XmlRpcValue list;
  list[0] = std::string("0a:1b:2c:3d:4e:5f");
  list[1] = std::string("02:00:00:00:00:01");
  EXPECT_EQ(parse_target_macs(list, two_nodes()), m);
  XmlRpc::XmlRpcValue text(std::string("0a:1b:2c:3d:4e:5f, 02:00:00:00:00:01"));
  EXPECT_EQ(parse_target_macs(text, two_nodes()), m);
}

void expect_config_error(const XmlRpc::XmlRpcValue& v, const std::string& key, const std::string& words) {
  try {
    parse_target_macs(v, two_nodes());
    ADD_FAILURE() << "no error for " << words;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(TargetMacs, BadValuesNameTheParameter) {
  XmlRpc::XmlRpcValue unknown;
  unknown["nobody"] = std::string("0a:1b:2c:3d:4e:5f");
  expect_config_error(unknown, "~target_macs.nobody", "no node of that name");
  XmlRpc::XmlRpcValue malformed;
  malformed["target"] = std::string("0a:1b:2c:3d:4e");
  expect_config_error(malformed, "~target_macs.target", "not a MAC address");
  expect_config_error(XmlRpc::XmlRpcValue(std::string("0a:1b:2c:3d:4e:5f,0A-1B-2C-3D-4E-5F")), "~target_macs.relay",
                      "given twice");
  expect_config_error(XmlRpc::XmlRpcValue(std::string(",02:00:00:00:00:01")), "~target_macs",
                      "no MAC for node 'target'");
  expect_config_error(XmlRpc::XmlRpcValue(), "~target_macs", "required");
  expect_config_error(XmlRpc::XmlRpcValue(std::string("0a:1b:2c:3d:4e:5f,02:00:00:00:00:01,02:00:00:00:00:02")),
                      "~target_macs", "the scenario has 2 node(s)");
}

// ---- odometry ----

TEST(OdometryTrack, InterpolatesAndDropsWhatIsOutOfOrderOrNotFinite) {
  OdometryTrack t(OdometryLimits{});
  EXPECT_EQ(t.add(0.0, {0, 0, 0}), OdometryTrack::Added::kAccepted);
  EXPECT_EQ(t.add(1.0, {0.4, 0.2, 0}), OdometryTrack::Added::kAccepted);
  EXPECT_EQ(t.add(1.0, {9, 9, 0}), OdometryTrack::Added::kOutOfOrder);
  EXPECT_EQ(t.add(1.5, {kNan, 0, 0}), OdometryTrack::Added::kNonFinite);
  EXPECT_TRUE(t.position_at(0.5).isApprox(Vec2(0.2, 0.1)));
  EXPECT_TRUE(t.position_at(-1.0).isApprox(Vec2(0, 0)));
  EXPECT_TRUE(t.position_at(5.0).isApprox(Vec2(0.4, 0.2)));
  EXPECT_EQ(t.counts().out_of_order, 1U);
  EXPECT_EQ(t.counts().non_finite, 1U);
}

TEST(OdometryTrack, AJumpIsRemovedAndTheLoopFrameStaysContinuous) {
  OdometryTrack t(OdometryLimits{});  // 0.5 m/s + 0.5 m slack
  t.add(0.0, {1, 1, 0});
  t.add(0.1, {1.05, 1, 0});
  EXPECT_EQ(t.add(0.2, {6.05, -2, 0}), OdometryTrack::Added::kJump);  // a reset to another frame
  EXPECT_TRUE(t.latest().position().isApprox(Vec2(1.05, 1)));
  t.add(0.3, {6.10, -2, 0});  // the base drives on in the new raw frame
  EXPECT_TRUE(t.latest().position().isApprox(Vec2(1.10, 1)));
  // Estimates go back to the raw frame the base reports now.
  EXPECT_TRUE(t.to_raw(Vec2(2.0, 3.0)).isApprox(Vec2(7.0, 0.0)));
  // A spike and back: two jumps that cancel.
  t.add(0.4, {30, 30, 0});
  t.add(0.5, {6.15, -2, 0});
  EXPECT_EQ(t.counts().jumps, 3U);
  EXPECT_NEAR((t.latest().position() - Vec2(1.15, 1)).norm(), 0.0, 0.05 + 1e-9);
}

TEST(OdometryTrack, AHeadingJumpRotatesTheFrameBack) {
  OdometryTrack t(OdometryLimits{});
  t.add(0.0, {0, 0, 0});
  t.add(0.1, {0.05, 0, 0});
  EXPECT_EQ(t.add(0.2, {0, 0, 1.5707963}), OdometryTrack::Added::kJump);  // reset, turned a quarter
  t.add(0.3, {0, 0.05, 1.5707963});                                       // drives forward: +y in the new raw frame
  EXPECT_NEAR(t.latest().yaw, 0.0, 1e-6);
  EXPECT_TRUE(t.latest().position().isApprox(Vec2(0.10, 0.0), 1e-6));
}

// ---- the controller on a simulated base ----

// A base that applies each twist for one control period in steps of 0.01 s: differential or
// holonomic, stopped at x = wall_x (a bumper-less wall).
struct SimBase {
  Pose2 pose;
  double wall_x = 1e9;
  void apply(const Twist2& t, double dt) {
    for (int i = 0; i < 5; ++i) {
      const double h = dt / 5, mid = pose.yaw + 0.5 * t.wz * h;
      const double nx = pose.x + h * (std::cos(mid) * t.vx - std::sin(mid) * t.vy);
      pose.y += h * (std::sin(mid) * t.vx + std::cos(mid) * t.vy);
      pose.x = std::min(nx, wall_x);
      pose.yaw += t.wz * h;
    }
  }
};

ControlLimits limits(bool holonomic) {
  ControlLimits l;
  l.max_speed_mps = 1.0;
  l.max_turn_rate_radps = 1.5;
  l.holonomic = holonomic;
  return l;
}

// Runs a command to completion; returns the control periods it took.
int run(CommandExecutor& ex, SimBase& base, double& now, double dt, bool fresh = true) {
  int ticks = 0;
  while (ex.busy() && ticks < 2000) {
    base.apply(ex.tick(now, base.pose, fresh), dt);
    now += dt;
    ++ticks;
  }
  return ticks;
}

TEST(Controller, AChainOfShortMovesRunsAtSpeedOnBothBases) {
  for (const bool holonomic : {false, true}) {
    const double dt = 0.05;
    CommandExecutor ex(limits(holonomic), dt);
    SimBase base;
    double now = 0.0;
    // 40 moves of 0.1 m curving left by 0.05 rad each (continuous taxis's control steps).
    Vec2 commanded = Vec2::Zero();
    double heading = 0.0;
    base.apply({0, 0, 0}, dt);
    const double start = now;
    for (int m = 0; m < 40; ++m) {
      const Vec2 d(0.1 * std::cos(heading), 0.1 * std::sin(heading));
      commanded += d;
      heading += 0.05;
      ex.begin_move(d, base.pose, now);
      run(ex, base, now, dt);
      EXPECT_FALSE(ex.outcome().blocked);
    }
    const double speed = 4.0 / (now - start);
    EXPECT_GT(speed, 0.8) << (holonomic ? "holonomic" : "differential");
    EXPECT_LT((base.pose.position() - commanded).norm(), 0.12) << (holonomic ? "holonomic" : "differential");
  }
}

TEST(Controller, ADifferentialBaseBacksUpToATargetBehindItAndTurnsToOneBeside) {
  const double dt = 0.05;
  CommandExecutor ex(limits(false), dt);
  SimBase base;
  double now = 0.0;
  ex.begin_move(Vec2(-1.0, 0.0), base.pose, now);
  run(ex, base, now, dt);
  EXPECT_NEAR(base.pose.x, -1.0, 0.06);
  EXPECT_NEAR(base.pose.yaw, 0.0, 0.05);  // backed up, never turned
  EXPECT_LT(now, 1.5);
  ex.begin_move(Vec2(0.0, 1.0), base.pose, now);
  run(ex, base, now, dt);
  EXPECT_NEAR((base.pose.position() - Vec2(-1.0, 1.0)).norm(), 0.0, 0.1);
}

TEST(Controller, AMoveIntoAWallIsBlockedSoonWithTheMovesReverseAsNormal) {
  const double dt = 0.05;
  ControlLimits l = limits(false);
  l.stall_time_s = 0.3;
  CommandExecutor ex(l, dt);
  SimBase base;
  base.wall_x = 0.5;
  double now = 0.0;
  ex.begin_move(Vec2(1.0, 0.0), base.pose, now);
  run(ex, base, now, dt);
  EXPECT_TRUE(ex.outcome().blocked);
  EXPECT_EQ(ex.outcome().reason, "stalled");
  EXPECT_TRUE(ex.outcome().contact_normal.isApprox(Vec2(-1.0, 0.0)));
  EXPECT_LT(now, 0.5 + 0.3 + 0.2);  // reached the wall at 0.5 s, stalled 0.3 s later
}

TEST(Controller, StaleInputsGiveZeroTwistAndTheCommandWaits) {
  const double dt = 0.05;
  CommandExecutor ex(limits(false), dt);
  SimBase base;
  double now = 0.0;
  ex.begin_hold(1.0, now);
  for (int i = 0; i < 10; ++i) base.apply(ex.tick(now, base.pose, true), dt), now += dt;  // 0.5 s held
  for (int i = 0; i < 40; ++i) {  // 2 s stale: the hold is extended
    EXPECT_TRUE(ex.tick(now, base.pose, false).is_zero());
    EXPECT_STREQ(ex.state(), "waiting");
    now += dt;
  }
  EXPECT_TRUE(ex.busy());
  run(ex, base, now, dt);
  EXPECT_NEAR(now, 3.0, 2 * dt);
  ex.begin_move(Vec2(1.0, 0.0), base.pose, now);
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(ex.tick(now += dt, base.pose, false).is_zero());
  EXPECT_TRUE(ex.busy());  // no timeout while it waits
  run(ex, base, now, dt);
  EXPECT_FALSE(ex.outcome().blocked);
  EXPECT_NEAR(base.pose.x, 1.0, 0.06);
}

// Issue 26, item 2 (the end-to-end test under CPU load): a move that reaches the end of its
// segment beside the target is not over. Here the base is pushed 0.9 m sideways 0.1 m before the
// end of a 2 m move; before, the executor declared it arrived there (its completion looked only along the
// segment), and rftaxis_ros's final move ended up to a metre from its estimate.
TEST(Controller, AMoveThatEndsBesideItsTargetIsNotArrived) {
  for (const bool holonomic : {false, true}) {
    const double dt = 0.05;
    CommandExecutor ex(limits(holonomic), dt);
    SimBase base;
    double now = 0.0;
    ex.begin_move(Vec2(2.0, 0.0), base.pose, now);
    while (ex.busy() && base.pose.x < 1.9 && now < 10.0) base.apply(ex.tick(now, base.pose, true), dt), now += dt;
    ASSERT_TRUE(ex.busy());
    base.pose.y += 0.9;  // near the end, a shove across the segment (a cross-track error not taken out)
    run(ex, base, now, dt);
    EXPECT_FALSE(ex.outcome().blocked) << ex.outcome().reason;
    EXPECT_LT((base.pose.position() - Vec2(2.0, 0.0)).norm(), 0.1) << (holonomic ? "holonomic" : "differential");
  }
}

// Odometry that arrives late (a starved subscriber: its newest stamp falls behind the clock) shows
// no progress for a while though the base drives on: not a stall. A stall needs stall_time_s by
// the clock and by the odometry's own stamps.
TEST(Controller, LateOdometryIsNotAStall) {
  const double dt = 0.05;
  ControlLimits l = limits(false);
  l.stall_time_s = 0.3;
  CommandExecutor ex(l, dt);
  SimBase base;
  double now = 0.0;
  ex.begin_move(Vec2(2.0, 0.0), base.pose, now);
  for (int i = 0; i < 10; ++i) base.apply(ex.tick(now, base.pose, true, now), dt), now += dt;
  // 0.5 s of ticks that see the same pose, stamped when it was taken: the base is not stalled.
  const Pose2 seen = base.pose;
  const double seen_at = now;
  for (int i = 0; i < 10; ++i) base.apply(ex.tick(now, seen, true, seen_at), dt), now += dt;
  EXPECT_TRUE(ex.busy()) << ex.outcome().reason;
  while (ex.busy() && now < 20.0) base.apply(ex.tick(now, base.pose, true, now), dt), now += dt;
  EXPECT_FALSE(ex.outcome().blocked) << ex.outcome().reason;
  // The same pose with fresh stamps (a base that really stands) is one.
  ex.begin_move(Vec2(2.0, 0.0), base.pose, now);
  const Pose2 stuck = base.pose;
  for (int i = 0; i < 20 && ex.busy(); ++i) ex.tick(now, stuck, true, now), now += dt;
  EXPECT_TRUE(ex.outcome().blocked);
  EXPECT_EQ(ex.outcome().reason, "stalled");
}

TEST(Controller, LimitsAreValidatedByName) {
  ControlLimits l;
  l.max_speed_mps = -1;
  try {
    l.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "~max_speed_mps");
    EXPECT_NE(std::string(e.what()).find("got -1"), std::string::npos);
  }
}

// ---- the scenario and the whole loop offline ----

TEST(TaxisLoop, APartialScenarioHasTheLoopsSectionsOnly) {
  const std::string file = RFTAXIS_ROS_TEST_DIR "/partial.yaml";
  std::ofstream(file) << "robot: {speed_mps: 0.3}\ntaxis: {algorithm: spsa, max_step_m: 0.5}\nobjective: {seek: ap}\n"
                         "radio: {packet_rate_hz: 10}\n";
  ros_bridge::TaxisLoop loop(file);
  EXPECT_EQ(loop.settings().node_names, std::vector<std::string>{"ap"});
  EXPECT_EQ(loop.settings().algorithm, "spsa");
  EXPECT_TRUE(loop.settings().goto_style);
  EXPECT_EQ(loop.settings().packet_rate_hz, 10.0);
  EXPECT_EQ(loop.settings().speed_mps, 0.3);
  std::ofstream(file) << "taxis: {algorithm: fdsa}\n";  // no objective, no nodes: names from ~target_macs
  EXPECT_EQ(ros_bridge::TaxisLoop(file, {"a", "b"}).settings().node_names, (std::vector<std::string>{"a", "b"}));
  EXPECT_THROW(ros_bridge::TaxisLoop{file}, ConfigError);
  EXPECT_THROW(ros_bridge::TaxisLoop(RFTAXIS_SOURCE_DIR "/examples/flying_3d.yaml"), ConfigError);
}

// Issue 26, item 2: continuous taxis's step guard (the default ~max_move_m) covers its longest move,
// the final one to its estimate: escape_m + 4/3 prominence_radius_m (+ 1.5 m, the peak fit's search
// radius, with fit_peak) + 0.5 m, at most the world's diagonal + 0.5 m. It was a fixed 5.5 m, shorter
// than the 8 m escape leg (on main at 85f0dfb the e2e test's episode 5 had a final move of 13.2 m
// clipped to it).
TEST(TaxisLoop, TheContinuousStepGuardCoversItsFinalMove) {
  ros_bridge::TaxisLoop office(kOffice);
  EXPECT_NEAR(office.settings().longest_move_m, 8.0 + 4.0 * 4.0 / 3.0 + 1.5 + 0.5, 1e-12);
  EXPECT_GT(office.settings().longest_move_m, 13.2);
  const std::string file = RFTAXIS_ROS_TEST_DIR "/continuous_guard.yaml";
  std::ofstream(file) << "taxis: {algorithm: continuous, continuous: {escape_m: 12, prominence_radius_m: 3, "
                         "fit_peak: false}}\nobjective: {seek: ap}\n";
  EXPECT_NEAR(ros_bridge::TaxisLoop(file).settings().longest_move_m, 12.0 + 4.0 + 0.5, 1e-12);
  std::ofstream(file) << "world: {dimensions: 2, bounds: {min: [0, 0], max: [6, 8]}}\n"
                         "nodes: [{name: ap, position: [3, 4]}]\ntaxis: {algorithm: continuous}\n"
                         "objective: {seek: ap}\nrobot: {start: [1, 1]}\n";
  EXPECT_NEAR(ros_bridge::TaxisLoop(file).settings().longest_move_m, 10.0 + 0.5, 1e-12);  // the diagonal
}

// A Drive + RssiSource: the fake world stepped by the controller on a differential base, with one
// step (20 ms) of command latency, as rftaxis_ros drives rftaxis_fake_robot.
class OfflineBase final : public robot::Drive, public robot::RssiSource {
 public:
  OfflineBase(ros_bridge::FakeWorld& world, ControlLimits l)
      : world_(world), ex_(l, kPeriod), track_(OdometryLimits{}) {
    sense();
  }
  robot::MoveResult move_by(const VecN& d) override {
    const Pose2 s = track_.latest();
    ex_.begin_move(d.head<2>(), s, world_.now_s());
    while (ex_.busy()) tick();
    return {VecN(track_.latest().position() - s.position()), ex_.outcome().blocked, VecN(ex_.outcome().contact_normal)};
  }
  void hold(double t) override {
    ex_.begin_hold(t, world_.now_s());
    while (ex_.busy()) tick();
  }
  double now_s() const override { return world_.now_s(); }
  VecN odometry_at(double t) const override { return VecN(track_.position_at(t)); }
  VecN odometry() const override { return VecN(track_.latest().position()); }
  int dimensions() const override { return 2; }
  void poll(double until_s, std::vector<robot::RssiReading>& out) override {
    std::size_t i = 0;
    for (; i < heard_.size() && heard_[i].time_s <= until_s; ++i) out.push_back(heard_[i]);
    heard_.erase(heard_.begin(), heard_.begin() + static_cast<long>(i));
  }

 private:
  static constexpr double kPeriod = 0.05, kStep = 0.02;
  void sense() {
    const Vec2 o = world_.odometry();
    track_.add(world_.now_s(), {o.x(), o.y(), yaw_});
    world_.poll(world_.now_s(), heard_);
  }
  void tick() {
    const Twist2 t = ex_.tick(world_.now_s(), track_.latest(), true);
    for (int i = 0; i < 2; ++i) {  // 2 steps of 20 ms... and a 10 ms rest: 50 ms
      const double h = i == 0 ? kStep : kPeriod - kStep;
      const Twist2 c = i == 0 ? applied_ : t;  // the new twist arrives one step late
      const double wz = std::clamp(c.wz, -2.0, 2.0), mid = yaw_ + 0.5 * wz * h;
      world_.step(h * Vec2(std::cos(mid) * c.vx, std::sin(mid) * c.vx), h);
      yaw_ += wz * h;
      sense();
    }
    applied_ = t;
  }
  ros_bridge::FakeWorld& world_;
  CommandExecutor ex_;
  OdometryTrack track_;
  double yaw_ = 0.0;
  Twist2 applied_{};
  std::vector<robot::RssiReading> heard_;
};

TEST(OfflineLoop, ContinuousTaxisOnADifferentialBaseFindsTheNode) {
  ros_bridge::TaxisLoop loop(kOffice);
  int successes = 0;
  for (std::uint64_t episode = 0; episode < 4; ++episode) {
    ros_bridge::FakeWorld world(kOffice, 0, episode);
    ControlLimits l;
    l.max_speed_mps = world.info().speed_mps;
    l.stall_time_s = 0.3;
    OfflineBase base(world, l);
    const ros_bridge::LoopReport r = loop.run(base, base, loop.settings().seed);
    const Vec2 estimate = world.truth().position.head<2>() + (r.estimate - base.odometry());
    const double error = (estimate - world.info().optimum.head<2>()).norm();
    std::printf("episode %lu: %s after %.1f s, estimate error %.2f m\n", static_cast<unsigned long>(episode),
                r.termination.c_str(), r.time_s, error);
    successes += error <= world.info().success_radius_m ? 1 : 0;
  }
  EXPECT_GE(successes, 3);  // deterministic: the run is the same every time
}

}  // namespace
}  // namespace rftaxis::ros_adapter
