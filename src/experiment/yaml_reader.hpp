#pragma once
// Strict reading of a YAML mapping: every key must be consumed, every value must have the right
// type and range, and every failure names the file, the line, the key path and the reason.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/vec.hpp"

namespace rftaxis::experiment::detail {

/// Where values came from: the file, and which key paths a --set replaced.
struct Source {
  std::string file;
  std::map<std::string, std::string> overridden;  // path -> "--set path=value"
};

class MapReader {
 public:
  MapReader(YAML::Node node, std::string path, const Source& source);

  bool has(const std::string& key) const;
  YAML::Node raw(const std::string& key) const;
  std::string key_path(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
  /// Where `key` was given, as fail() would name it: the file (with the --set that replaced it)
  /// and the 1-based line (0 when not from the file).
  std::pair<std::string, int> location(const std::string& key) const;
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& key_path, const std::string& reason) const;

  double number(const std::string& key, double fallback) const;
  double number(const std::string& key) const;  ///< required
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;  ///< required
  std::string text(const std::string& key, const std::string& fallback) const;
  /// A position/vector of `dims` numbers.
  Vec3 vector(const std::string& key, int dims) const;
  std::vector<std::string> text_list(const std::string& key) const;
  std::vector<double> number_list(const std::string& key) const;  ///< required
  /// One of `choices`, returns its index.
  int choice(const std::string& key, const std::vector<std::string>& choices, int fallback) const;
  MapReader map(const std::string& key) const;
  std::vector<MapReader> map_list(const std::string& key) const;

  /// Value checks: throw with the key and the value if the predicate fails.
  void check(const std::string& key, bool ok, const std::string& reason) const;

  /// Throws on the first key never read (typo or unsupported key).
  void finish() const;
  /// Keys present in this map (for "ignored" notes).
  std::vector<std::string> keys() const;

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_for(const std::string& key_path) const;
  double as_number(const YAML::Node& n, const std::string& key) const;
  YAML::Node node_;
  std::string path_;
  const Source* source_;
  mutable std::set<std::string> used_;
};

/// Applies `path=value` (YAML value) to the document; numeric path parts index sequences.
void apply_override(YAML::Node& root, const std::string& path, const std::string& value_yaml);

}  // namespace rftaxis::experiment::detail
