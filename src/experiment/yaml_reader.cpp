#include "yaml_reader.hpp"

#include <sstream>

namespace rftaxis::experiment::detail {

MapReader::MapReader(YAML::Node node, std::string path, const Source& source)
    : node_(std::move(node)), path_(std::move(path)), source_(&source) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) fail_at(node_, path_.empty() ? "<top>" : path_, "expected a mapping");
}

std::string MapReader::key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

std::string MapReader::file_for(const std::string& kp) const {
  for (const auto& [p, text] : source_->overridden)
    if (kp == p || kp.rfind(p + ".", 0) == 0) return source_->file + " (" + text + ")";
  return source_->file;
}

void MapReader::fail_at(const YAML::Node& node, const std::string& kp, const std::string& reason) const {
  const std::string file = file_for(kp);
  const int line = (file == source_->file && node && node.Mark().line >= 0) ? node.Mark().line + 1 : 0;
  throw ConfigError(file, line, kp, reason);
}

std::pair<std::string, int> MapReader::location(const std::string& key) const {
  const YAML::Node n = has(key) ? raw(key) : node_;
  const std::string file = file_for(key_path(key));
  return {file, (file == source_->file && n && n.Mark().line >= 0) ? n.Mark().line + 1 : 0};
}

void MapReader::fail(const std::string& key, const std::string& reason) const {
  const YAML::Node n = has(key) ? raw(key) : node_;
  fail_at(n, key_path(key), reason);
}

bool MapReader::has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YAML::Node MapReader::raw(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

double MapReader::as_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail_at(n, key_path(key), "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail_at(n, key_path(key), "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) fail_at(n, key_path(key), "must be finite, got " + n.Scalar());
  return v;
}

double MapReader::number(const std::string& key, double fallback) const {
  used_.insert(key);
  return has(key) ? as_number(node_[key], key) : fallback;
}

double MapReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return number(key, 0.0);
}

int MapReader::integer(const std::string& key, int fallback) const {
  const double v = number(key, fallback);
  if (v != std::floor(v) || std::abs(v) > 1e9) fail(key, "expected an integer, got " + node_[key].Scalar());
  return static_cast<int>(v);
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  used_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  try {
    if (n.IsScalar()) return n.as<bool>();
  } catch (const YAML::Exception&) {
  }
  fail_at(n, key_path(key), "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
}

std::string MapReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  return text(key, "");
}

std::string MapReader::text(const std::string& key, const std::string& fallback) const {
  used_.insert(key);
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail_at(n, key_path(key), "expected a string");
  return n.Scalar();
}

Vec3 MapReader::vector(const std::string& key, int dims) const {
  if (!has(key)) fail(key, "required key is missing");
  const YAML::Node n = raw(key);
  if (!n.IsSequence() || static_cast<int>(n.size()) != dims) {
    std::ostringstream why;
    why << "expected a list of " << dims << " numbers ([x, y" << (dims == 3 ? ", z" : "") << "] in metres)";
    fail_at(n, key_path(key), why.str());
  }
  Vec3 v = Vec3::Zero();
  for (int i = 0; i < dims; ++i) v[i] = as_number(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
  return v;
}

std::vector<std::string> MapReader::text_list(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  const YAML::Node n = raw(key);
  if (!n.IsSequence()) fail_at(n, key_path(key), "expected a list of names");
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) fail_at(item, key_path(key), "expected a list of names");
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<double> MapReader::number_list(const std::string& key) const {
  if (!has(key)) fail(key, "required key is missing");
  const YAML::Node n = raw(key);
  if (!n.IsSequence()) fail_at(n, key_path(key), "expected a list of numbers");
  std::vector<double> out;
  for (const auto& item : n) out.push_back(as_number(item, key));
  return out;
}

int MapReader::choice(const std::string& key, const std::vector<std::string>& choices, int fallback) const {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  const std::string v = text(key, "");
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == v) return static_cast<int>(i);
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(key, "unknown value '" + v + "' (one of: " + list + ")");
}

MapReader MapReader::map(const std::string& key) const {
  used_.insert(key);
  return MapReader(has(key) ? node_[key] : YAML::Node(YAML::NodeType::Map), key_path(key), *source_);
}

std::vector<MapReader> MapReader::map_list(const std::string& key) const {
  std::vector<MapReader> out;
  if (!has(key)) {
    used_.insert(key);
    return out;
  }
  const YAML::Node n = raw(key);
  if (!n.IsSequence()) fail_at(n, key_path(key), "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], key_path(key) + "[" + std::to_string(i) + "]", *source_);
  return out;
}

void MapReader::check(const std::string& key, bool ok, const std::string& reason) const {
  if (ok) return;
  std::string got;
  if (has(key) && node_[key].IsScalar()) got = ", got " + node_[key].Scalar();
  fail(key, reason + got);
}

void MapReader::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (!used_.count(key)) fail_at(kv.first, key_path(key), "unknown key");
  }
}

std::vector<std::string> MapReader::keys() const {
  std::vector<std::string> out;
  if (node_ && node_.IsMap())
    for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

namespace {
bool is_index(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}
void set_path(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const YAML::Node& value,
              const std::string& full) {
  const std::string& part = parts[i];
  const bool last = i + 1 == parts.size();
  if (node.IsSequence() && is_index(part)) {
    const std::size_t idx = std::stoul(part);
    if (idx >= node.size()) throw ConfigError("--set", 0, full, "index " + part + " is out of range");
    if (last) {
      node[idx] = value;
    } else {
      set_path(node[idx], parts, i + 1, value, full);
    }
    return;
  }
  if (!node.IsMap() && !node.IsNull()) throw ConfigError("--set", 0, full, "'" + part + "' is not inside a mapping");
  if (last) {
    node[part] = value;
    return;
  }
  if (!node[part] || node[part].IsNull() || node[part].IsScalar()) node[part] = YAML::Node(YAML::NodeType::Map);
  set_path(node[part], parts, i + 1, value, full);
}
}  // namespace

void apply_override(YAML::Node& root, const std::string& path, const std::string& value_yaml) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    if (part.empty()) throw ConfigError("--set", 0, path, "empty key in path");
    parts.push_back(part);
  }
  if (parts.empty()) throw ConfigError("--set", 0, path, "empty key path");
  YAML::Node value;
  try {
    value = YAML::Load(value_yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set", 0, path, std::string("value is not valid YAML: ") + e.msg);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  set_path(root, parts, 0, value, path);
}

}  // namespace rftaxis::experiment::detail
