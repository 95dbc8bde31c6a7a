#include "node_params.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "rftaxis/core/error.hpp"

namespace rftaxis::ros_adapter {

namespace {

using XmlRpc::XmlRpcValue;

[[noreturn]] void fail(const std::string& node, const std::string& name, const std::string& reason) {
  throw ConfigError(node, 0, "~" + name, reason);
}

std::string shown(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// XmlRpcValue's conversions are non-const.
XmlRpcValue& mut(const XmlRpcValue& v) { return const_cast<XmlRpcValue&>(v); }

}  // namespace

std::string describe_param(const XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpcValue::TypeBoolean:
      return std::string("a boolean ") + (static_cast<bool>(mut(v)) ? "true" : "false");
    case XmlRpcValue::TypeInt:
      return "the integer " + std::to_string(static_cast<int>(mut(v)));
    case XmlRpcValue::TypeDouble: {
      std::ostringstream o;
      o.precision(17);
      o << static_cast<double>(mut(v));
      return "the number " + o.str();
    }
    case XmlRpcValue::TypeString:
      return "a string '" + static_cast<std::string>(mut(v)) + "'";
    case XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpcValue::TypeStruct:
      return "a mapping";
    case XmlRpcValue::TypeDateTime:
      return "a date";
    case XmlRpcValue::TypeBase64:
      return "binary data";
    default:
      return "nothing";
  }
}

double param_number(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  double x = 0.0;
  if (v.getType() == XmlRpcValue::TypeInt) {
    x = static_cast<int>(mut(v));
  } else if (v.getType() == XmlRpcValue::TypeDouble) {
    x = static_cast<double>(mut(v));
  } else {
    fail(node, name, "must be a number, got " + describe_param(v));
  }
  if (!std::isfinite(x)) fail(node, name, "must be finite, got " + shown(x));
  return x;
}

double param_positive(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  const double x = param_number(v, node, name);
  if (!(x > 0.0)) fail(node, name, "must be > 0, got " + shown(x));
  return x;
}

double param_non_negative(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  const double x = param_number(v, node, name);
  if (!(x >= 0.0)) fail(node, name, "must be >= 0, got " + shown(x));
  return x;
}

bool param_bool(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  if (v.getType() != XmlRpcValue::TypeBoolean) fail(node, name, "must be true or false, got " + describe_param(v));
  return static_cast<bool>(mut(v));
}

std::string param_string(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  if (v.getType() != XmlRpcValue::TypeString) fail(node, name, "must be a string, got " + describe_param(v));
  return static_cast<std::string>(mut(v));
}

int param_int(const XmlRpcValue& v, const std::string& node, const std::string& name, int min_value) {
  if (v.getType() != XmlRpcValue::TypeInt) fail(node, name, "must be an integer, got " + describe_param(v));
  const int x = static_cast<int>(mut(v));
  if (x < min_value) fail(node, name, "must be >= " + std::to_string(min_value) + ", got " + std::to_string(x));
  return x;
}

std::uint64_t param_uint64(const XmlRpcValue& v, const std::string& node, const std::string& name) {
  if (v.getType() == XmlRpcValue::TypeInt) {
    const int x = static_cast<int>(mut(v));
    if (x < 0) fail(node, name, "must be >= 0, got " + std::to_string(x));
    return static_cast<std::uint64_t>(x);
  }
  if (v.getType() == XmlRpcValue::TypeString) {
    const std::string text = static_cast<std::string>(mut(v));
    std::uint64_t x = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, x);
    if (text.empty() || text[0] == '-' || ec != std::errc() || ptr != end)
      fail(node, name, "must be an integer in [0, 18446744073709551615], got " + describe_param(v));
    return x;
  }
  // roscpp turns `_seed:=3000000000` (beyond 32 bits) into a double: exact up to 2^53.
  if (v.getType() == XmlRpcValue::TypeDouble) {
    const double x = static_cast<double>(mut(v));
    if (x >= 0.0 && x <= 9007199254740992.0 && x == std::floor(x)) return static_cast<std::uint64_t>(x);
    fail(node, name,
         "must be an integer in [0, 2^53] as a number, or up to 2^64 - 1 as a string of digits (type=\"str\" in a "
         "launch file), got " +
             describe_param(v));
  }
  fail(node, name, "must be an integer >= 0 (a 64-bit one as a string of digits), got " + describe_param(v));
}

bool ParamReader::get(const std::string& name, XmlRpcValue& v) const { return nh_.getParam(name, v); }

double ParamReader::number(const std::string& name, double fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_number(v, node_, name) : fallback;
}

double ParamReader::positive(const std::string& name, double fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_positive(v, node_, name) : fallback;
}

double ParamReader::non_negative(const std::string& name, double fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_non_negative(v, node_, name) : fallback;
}

bool ParamReader::flag(const std::string& name, bool fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_bool(v, node_, name) : fallback;
}

std::string ParamReader::text(const std::string& name, const std::string& fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_string(v, node_, name) : fallback;
}

int ParamReader::integer(const std::string& name, int fallback, int min_value) const {
  XmlRpcValue v;
  return get(name, v) ? param_int(v, node_, name, min_value) : fallback;
}

std::uint64_t ParamReader::uint64(const std::string& name, std::uint64_t fallback) const {
  XmlRpcValue v;
  return get(name, v) ? param_uint64(v, node_, name) : fallback;
}

}  // namespace rftaxis::ros_adapter
