#include "node_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "node_params.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::ros_adapter {

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& reason) {
  throw ConfigError("rftaxis_ros", 0, key, reason);
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string as_string(const XmlRpc::XmlRpcValue& v, const std::string& key) {
  if (v.getType() != XmlRpc::XmlRpcValue::TypeString) fail(key, "must be a string MAC address");
  return static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v));
}

}  // namespace

std::map<std::string, std::uint32_t> parse_target_macs(const XmlRpc::XmlRpcValue& value,
                                                       const ros_bridge::TaxisSettings& settings) {
  const std::string key = "~target_macs";
  std::vector<std::pair<std::string, std::string>> pairs;  // node name, MAC text
  XmlRpc::XmlRpcValue v = value;
  auto by_index = [&](std::size_t i, const std::string& mac) {
    if (i >= settings.node_names.size())
      fail(key, "MAC '" + mac + "' is number " + std::to_string(i) + " but the scenario has " +
                    std::to_string(settings.node_names.size()) + " node(s)");
    pairs.emplace_back(settings.node_names[i], mac);
  };
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct:
      for (auto it = v.begin(); it != v.end(); ++it)
        pairs.emplace_back(it->first, as_string(it->second, key + "." + it->first));
      break;
    case XmlRpc::XmlRpcValue::TypeArray:
      for (int i = 0; i < v.size(); ++i)
        by_index(static_cast<std::size_t>(i), as_string(v[i], key + "[" + std::to_string(i) + "]"));
      break;
    case XmlRpc::XmlRpcValue::TypeString: {
      std::stringstream ss(static_cast<std::string>(v));
      std::string item;
      std::size_t i = 0;
      while (std::getline(ss, item, ',')) {
        item.erase(0, item.find_first_not_of(" \t"));
        item.erase(item.find_last_not_of(" \t") + 1);
        if (!item.empty()) by_index(i, item);  // an empty item: no MAC for node i
        ++i;
      }
      break;
    }
    case XmlRpc::XmlRpcValue::TypeInvalid:
      fail(key, "required: the MAC address of each node the objective uses");
    default:
      fail(key, "must be a mapping {node: MAC}, a list of MACs or a comma-separated string");
  }
  std::map<std::string, std::uint32_t> out;
  for (const auto& [name, text] : pairs) {
    const auto node = std::find(settings.node_names.begin(), settings.node_names.end(), name);
    if (node == settings.node_names.end()) fail(key + "." + name, "no node of that name in the scenario");
    const auto mac = ros_bridge::canonical_mac(text);
    if (!mac) fail(key + "." + name, "not a MAC address: '" + text + "'");
    if (out.count(*mac)) fail(key + "." + name, "MAC " + *mac + " given twice");
    out[*mac] = static_cast<std::uint32_t>(node - settings.node_names.begin());
  }
  for (const auto& needed : settings.objective_nodes) {
    const auto index = static_cast<std::uint32_t>(
        std::find(settings.node_names.begin(), settings.node_names.end(), needed) - settings.node_names.begin());
    const bool has = std::any_of(out.begin(), out.end(), [&](const auto& kv) { return kv.second == index; });
    if (!has) fail(key, "no MAC for node '" + needed + "', which the objective uses");
  }
  return out;
}

NodeConfig read_node_config(const ros::NodeHandle& nh, std::unique_ptr<ros_bridge::TaxisLoop>& loop) {
  NodeConfig c;
  const ParamReader p(nh, "rftaxis_ros");
  c.scenario = p.text("scenario", "");
  if (c.scenario.empty())
    fail("~scenario", "required: a scenario YAML with the taxis, objective and robot sections");
  XmlRpc::XmlRpcValue macs;
  nh.getParam("target_macs", macs);
  // Node names for a scenario without nodes: the keys of a ~target_macs mapping.
  std::vector<std::string> names;
  if (macs.getType() == XmlRpc::XmlRpcValue::TypeStruct)
    for (auto it = macs.begin(); it != macs.end(); ++it) names.push_back(it->first);
  loop = std::make_unique<ros_bridge::TaxisLoop>(c.scenario, names);
  const ros_bridge::TaxisSettings& s = loop->settings();
  c.macs = parse_target_macs(macs, s);

  c.drive = p.text("drive", "cmd_vel");
  if (c.drive != "cmd_vel" && c.drive != "move_base")
    fail("~drive", "must be cmd_vel or move_base, got '" + c.drive + "'");
  if (c.drive == "move_base" && !s.goto_style && s.algorithm != "chemotaxis")
    fail("~drive",
         "move_base takes goals; taxis.algorithm " + s.algorithm + " steers continuously in short moves: use cmd_vel");
  c.interface = p.text("interface", "");

  DriveSettings& d = c.drive_settings;
  ControlLimits& l = d.control;
  l.max_speed_mps = p.positive("max_speed_mps", s.speed_mps);
  l.max_turn_rate_radps = p.positive("max_turn_rate_radps", 1.5);
  l.goal_tolerance_m = p.positive("goal_tolerance_m", 0.03);
  l.heading_gain = p.positive("heading_gain", 3.0);
  l.cross_gain = p.positive("cross_gain", 2.0);
  l.align_rad = p.positive("align_rad", 0.5);
  l.holonomic = p.flag("holonomic", false);
  l.reverse = p.flag("reverse", true);
  l.stall_distance_m = p.positive("stall_distance_m", 0.05);
  // A stall: less than stall_distance_m in the time the base takes to drive four times that.
  l.stall_time_s = p.positive("stall_time_s", std::max(0.3, 4.0 * l.stall_distance_m / l.max_speed_mps));
  l.validate();
  d.control_period_s = 1.0 / p.positive("control_rate_hz", 20.0);
  d.max_move_m = p.positive("max_move_m", s.longest_move_m);
  d.odom_timeout_s = p.positive("odom_timeout_s", 0.5);
  d.rssi_timeout_s = p.positive("rssi_timeout_s", std::max(1.0, 20.0 / s.packet_rate_hz));
  d.move_base_timeout_s = p.positive("move_base_timeout_s", 60.0);
  d.move_base_action = p.text("move_base_action", "move_base");
  c.odom_jump_m = p.positive("odom_jump_m", 0.5);
  c.odom_jump_rad = p.positive("odom_jump_rad", 0.5);
  c.rssi_grace_s = p.positive("rssi_grace_s", 1.5 / s.packet_rate_hz);
  c.status_rate_hz = p.positive("status_rate_hz", 1.0);
  c.seed = p.uint64("seed", s.seed);
  c.rssi_range.min_dbm = p.number("rssi_min_dbm", c.rssi_range.min_dbm);
  c.rssi_range.max_dbm = p.number("rssi_max_dbm", c.rssi_range.max_dbm);
  if (!(c.rssi_range.min_dbm < c.rssi_range.max_dbm))
    fail("~rssi_max_dbm", "must be > ~rssi_min_dbm (" + number(c.rssi_range.min_dbm) + "), got " +
                              number(c.rssi_range.max_dbm));
  c.readings_log = p.text("readings_log", "");
  c.exit_when_done = p.flag("exit_when_done", false);
  if (l.max_speed_mps < s.speed_mps) loop->set_speed_mps(l.max_speed_mps);
  return c;
}

}  // namespace rftaxis::ros_adapter
