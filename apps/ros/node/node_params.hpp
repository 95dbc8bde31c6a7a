#pragma once
// Typed reading of a node's private parameters (~NAME), shared by rftaxis_ros and
// rftaxis_fake_robot. `nh.param(name, v, fallback)` uses the fallback when the parameter has the
// wrong type, without a word (`~max_speed_mps: '0.3'`, a string, became the scenario's speed):
// here a parameter that is set but of the wrong type, or out of its range, is a ConfigError
// "NODE: ~NAME: REASON", naming the value. An unset parameter takes its fallback.
//
// The checks work on the XML-RPC value (the param_* functions), so they are tested without a master.
// Numbers: an XML-RPC int or double. Integers: an XML-RPC int (32 bits); a 64-bit one (the seed)
// may also be a string of decimal digits, since XML-RPC has no 64-bit integer, or a double that is
// an integer up to 2^53 (roscpp makes `_seed:=3000000000` a double).
#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <cstdint>
#include <string>

namespace rftaxis::ros_adapter {

/// What the value is, for a message: "a string '0.3'", "a boolean true", "a list", ...
std::string describe_param(const XmlRpc::XmlRpcValue& v);

/// The value as a finite number (int or double); else ConfigError(node, "~" + name, ...).
double param_number(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);
/// A number > 0.
double param_positive(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);
/// A number >= 0.
double param_non_negative(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);
bool param_bool(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);
std::string param_string(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);
/// An integer >= min_value (an XML-RPC int; not a double, not a string).
int param_int(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name, int min_value);
/// An integer in [0, 2^64 - 1]: an XML-RPC int >= 0, an integral double in [0, 2^53], or a string of
/// decimal digits.
std::uint64_t param_uint64(const XmlRpc::XmlRpcValue& v, const std::string& node, const std::string& name);

/// The param_* checks over a node handle's private parameters, with fallbacks for unset ones.
class ParamReader {
 public:
  ParamReader(const ros::NodeHandle& nh, std::string node) : nh_(nh), node_(std::move(node)) {}
  double number(const std::string& name, double fallback) const;
  double positive(const std::string& name, double fallback) const;
  double non_negative(const std::string& name, double fallback) const;
  bool flag(const std::string& name, bool fallback) const;
  std::string text(const std::string& name, const std::string& fallback) const;
  int integer(const std::string& name, int fallback, int min_value) const;
  std::uint64_t uint64(const std::string& name, std::uint64_t fallback) const;
  /// Whether ~name is set at all.
  bool has(const std::string& name) const { return nh_.hasParam(name); }

 private:
  bool get(const std::string& name, XmlRpc::XmlRpcValue& v) const;
  const ros::NodeHandle& nh_;
  std::string node_;
};

}  // namespace rftaxis::ros_adapter
