#pragma once
// rftaxis_ros's parameters, read once at start into a struct and validated like a scenario: a bad
// value, or one of the wrong type, is a ConfigError naming the parameter and the value (node_params.hpp;
// docs/ros.md has the table).
#include <ros/node_handle.h>

#include <cstdint>
#include <map>
#include <string>

#include "drives.hpp"
#include "rssi_input.hpp"
#include "taxis_bridge.hpp"

namespace rftaxis::ros_adapter {

struct NodeConfig {
  std::string scenario;                       ///< ~scenario (required)
  std::map<std::string, std::uint32_t> macs;  ///< ~target_macs: canonical MAC -> node index
  std::string drive = "cmd_vel";              ///< ~drive: cmd_vel | move_base
  std::string interface;                      ///< ~interface: monitor interface ("" = the rssi topic)
  DriveSettings drive_settings;               ///< limits, rates, timeouts
  double odom_jump_m = 0.5, odom_jump_rad = 0.5;
  double rssi_grace_s = 0.05;
  double status_rate_hz = 1.0;
  std::uint64_t seed = 1;       ///< ~seed (default: the scenario's; 64 bits, a string of digits above 2^31)
  RssiRange rssi_range;         ///< ~rssi_min_dbm, ~rssi_max_dbm: readings outside are dropped, counted
  std::string readings_log;     ///< ~readings_log ("" = none)
  bool exit_when_done = false;  ///< ~exit_when_done
};

/// Reads ~scenario (building `loop`) and every other parameter; throws rftaxis::ConfigError.
NodeConfig read_node_config(const ros::NodeHandle& private_nh, std::unique_ptr<ros_bridge::TaxisLoop>& loop);

/// ~target_macs from its XML-RPC value: a mapping node name -> MAC, a list (the i-th MAC is node
/// i) or a string of comma-separated MACs (the same); MACs in either case, ':' or '-'. Throws
/// ConfigError for a malformed or repeated MAC, an unknown node name, or a node of the objective
/// left without one.
std::map<std::string, std::uint32_t> parse_target_macs(const XmlRpc::XmlRpcValue& value,
                                                       const ros_bridge::TaxisSettings& settings);

}  // namespace rftaxis::ros_adapter
