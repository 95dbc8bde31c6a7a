#include "rftaxis/experiment/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/sweep.hpp"
#include "yaml_reader.hpp"

namespace rftaxis::experiment {
namespace {

using detail::MapReader;

std::string flow_yaml(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

bool is_number(const std::string& text) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (!n.IsScalar()) return false;
    (void)n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string range_value(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);  // from + i step without 0.30000000000000004
  return buf;
}

// Unknown keys first: a misspelt key is the likeliest mistake, and reading the others first would
// report what it should have given instead.
void check_keys(const MapReader& m, const std::set<std::string>& known) {
  for (const std::string& k : m.keys())
    if (!known.count(k)) m.fail_at(m.node()[k], m.key_path(k), "unknown key");
}

// One key's values: `values: [...]` or `range: {from, to, step}` (inclusive of `to`).
std::vector<std::string> read_values(const MapReader& m) {
  const bool has_values = m.has("values"), has_range = m.has("range");
  if (has_values == has_range) m.fail(has_values ? "range" : "values", "give exactly one of values or range");
  std::vector<std::string> out;
  if (has_values) {
    const YAML::Node n = m.raw("values");
    if (!n.IsSequence()) m.fail_at(n, m.key_path("values"), "expected a list of values");
    for (const auto& item : n) {
      if (!item.IsScalar() && !item.IsSequence())
        m.fail_at(item, m.key_path("values"), "expected a scalar or a list, got a mapping");
      out.push_back(flow_yaml(item));
    }
    if (out.empty()) m.fail("values", "empty axis: give at least one value");
    return out;
  }
  const MapReader r = m.map("range");
  check_keys(r, {"from", "to", "step"});
  const double from = r.number("from"), to = r.number("to"), step = r.number("step");
  r.finish();
  r.check("step", step > 0.0, "must be > 0");
  if (to < from) r.fail("to", "empty axis: to < from");
  const double n = std::floor((to - from) / step + 1e-9);
  if (!(n < static_cast<double>(kMaxSweepPoints)))
    r.fail("step", "gives " + range_value(n + 1) + " values, more than the " + std::to_string(kMaxSweepPoints) +
                       " points a sweep may have");
  for (double i = 0; i <= n; ++i) out.push_back(range_value(from + i * step));
  return out;
}

}  // namespace

std::size_t SweepSpec::point_count() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::size_t> SweepSpec::point_steps(std::size_t p) const {
  std::vector<std::size_t> steps(axes.size());
  for (std::size_t i = axes.size(); i-- > 0;) {
    steps[i] = p % axes[i].values.size();
    p /= axes[i].values.size();
  }
  return steps;
}

std::vector<Override> SweepSpec::point_overrides(std::size_t p) const {
  std::vector<Override> out;
  const auto steps = point_steps(p);
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t k = 0; k < axes[i].keys.size(); ++k) out.push_back({axes[i].keys[k], axes[i].values[steps[i]][k]});
  return out;
}

Scenario SweepSpec::point_scenario(std::size_t p) const {
  std::vector<Override> all = base_overrides;
  for (auto& o : point_overrides(p)) all.push_back(std::move(o));
  return base_file.empty() ? parse_scenario(default_scenario_yaml(), "<built-in default>", all, survey_cache.get())
                           : parse_scenario(base_text, base_file, all, survey_cache.get());
}

std::vector<std::string> SweepSpec::columns() const {
  std::vector<std::string> out;
  for (const auto& a : axes) out.insert(out.end(), a.keys.begin(), a.keys.end());
  return out;
}

std::string SweepSpec::identity() const {
  std::ostringstream o;
  // The base scenario by its bytes, not its path: the same spec named from another folder is the
  // same sweep.
  o << "rftaxis sweep v1\nbase " << (base_file.empty() ? "<built-in default>" : "file") << "\n"
    << (base_file.empty() ? default_scenario_yaml() : base_text) << "\nruns " << runs << "\nseed " << seed << "\n";
  for (const auto& s : base_overrides) o << "set " << s.path << "=" << s.value << "\n";
  // The files the points read, by their bytes (a changed map or survey is another sweep).
  for (const auto& in : inputs) o << "input " << in.sha256 << "\n";
  for (const auto& a : axes) {
    o << "axis";
    for (const auto& k : a.keys) o << " " << k;
    o << "\n";
    for (const auto& row : a.values) {
      for (const auto& v : row) o << " " << v;
      o << "\n";
    }
  }
  return o.str();
}

std::vector<SweepIdentityItem> SweepSpec::identity_items() const {
  std::vector<SweepIdentityItem> out;
  if (!base_file.empty())
    out.push_back({std::filesystem::absolute(base_file).lexically_normal().string(), sha256_hex(base_text)});
  for (const auto& in : inputs) out.push_back({in.file.string(), in.sha256});
  return out;
}

SweepSpec parse_sweep_spec(const std::string& yaml, const std::string& file) {
  detail::Source src{file, {}};
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "<yaml>", e.msg);
  }
  if (!root.IsMap()) throw ConfigError(file, 1, "<top>", "expected a mapping (scenario, set, runs, seed, axes)");
  const MapReader top(root, "", src);
  check_keys(top, {"scenario", "set", "runs", "seed", "axes"});
  SweepSpec spec;
  spec.file = file;
  spec.text = yaml;
  // The base scenario, relative to the spec's folder.
  if (top.has("scenario")) {
    std::filesystem::path base(top.text("scenario"));
    if (base.is_relative()) base = std::filesystem::path(file).parent_path() / base;
    spec.base_file = base.lexically_normal().string();
    std::ifstream in(spec.base_file);
    if (!in) top.fail("scenario", "cannot open scenario file '" + spec.base_file + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    spec.base_text = ss.str();
  }
  std::set<std::string> seen;
  struct KeyAt {
    std::string key, key_path, file;
    int line = 0;
  };
  std::vector<KeyAt> axis_keys;  // where each axis key was given, to name it if no point uses it
  auto claim = [&](const MapReader& m, const std::string& field, const std::string& key) {
    if (!seen.insert(key).second) m.fail(field, "duplicate axis: " + key + " is swept (or set) twice");
  };
  if (top.has("set")) {
    const YAML::Node set = top.raw("set");
    if (!set.IsMap()) top.fail_at(set, "set", "expected a mapping of scenario keys to values");
    for (const auto& kv : set) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) top.fail_at(kv.first, "set." + key, "duplicate key");
      spec.base_overrides.push_back({key, flow_yaml(kv.second)});
    }
  }
  const double runs = top.number("runs");
  top.check("runs", runs >= 1 && runs == std::floor(runs) && runs <= 1e8, "must be an integer >= 1");
  spec.runs = static_cast<std::uint64_t>(runs);
  for (const MapReader& a : top.map_list("axes")) {
    SweepAxis axis;
    auto read_key = [&](const MapReader& m) {
      check_keys(m, {"key", "values", "range"});
      const std::string key = m.text("key");
      if (key.empty()) m.fail("key", "must name a scenario key, e.g. taxis.algorithm");
      claim(m, "key", key);
      const auto [where, line] = m.location("key");
      axis_keys.push_back({key, m.key_path("key"), where, line});
      axis.keys.push_back(key);
      return read_values(m);
    };
    if (a.has("zip")) {
      check_keys(a, {"zip"});
      const auto parts = a.map_list("zip");
      if (parts.size() < 2) a.fail("zip", "expected a list of at least two {key, values} axes");
      std::vector<std::vector<std::string>> columns;
      for (const auto& part : parts) {
        columns.push_back(read_key(part));
        part.finish();
        if (columns.back().size() != columns.front().size())
          part.fail("values", "zipped axes differ in length: " + std::to_string(columns.back().size()) +
                                  " values against " + std::to_string(columns.front().size()) + " for " +
                                  axis.keys.front());
      }
      for (std::size_t j = 0; j < columns.front().size(); ++j) {
        axis.values.emplace_back();
        for (const auto& c : columns) axis.values.back().push_back(c[j]);
      }
    } else {
      for (auto& v : read_key(a)) axis.values.push_back({std::move(v)});
    }
    a.finish();
    axis.numeric = true;
    for (const auto& row : axis.values)
      for (const auto& v : row) axis.numeric = axis.numeric && is_number(v);
    spec.axes.push_back(std::move(axis));
    // Issue 26: the size before any point is loaded (each axis has at most kMaxSweepPoints values,
    // so the product checked axis by axis cannot overflow).
    if (spec.point_count() > kMaxSweepPoints) {
      std::string product;
      for (const auto& ax : spec.axes) product += (product.empty() ? "" : " x ") + std::to_string(ax.values.size());
      a.fail(a.has("zip") ? "zip" : "key", "the sweep has " + std::to_string(spec.point_count()) + " points (" + product +
                                               "), more than the " + std::to_string(kMaxSweepPoints) + " it may have");
    }
  }
  if (spec.episode_count() > kMaxSweepEpisodes)
    top.fail("runs", std::to_string(spec.point_count()) + " points x " + std::to_string(spec.runs) + " runs = " +
                         std::to_string(spec.episode_count()) + " episodes, more than the " +
                         std::to_string(kMaxSweepEpisodes) + " a sweep may run");
  // The seed: given, or the base scenario's.
  const Scenario base = spec.base_file.empty()
                            ? parse_scenario(default_scenario_yaml(), "<built-in default>", spec.base_overrides,
                                             spec.survey_cache.get())
                            : parse_scenario(spec.base_text, spec.base_file, spec.base_overrides, spec.survey_cache.get());
  const double seed = top.number("seed", static_cast<double>(base.seed));
  top.check("seed", seed >= 0.0 && seed == std::floor(seed) && seed < 9.007199254740992e15,
            "must be a non-negative integer");
  spec.seed = static_cast<std::uint64_t>(seed);
  top.finish();
  // Every point must be a valid scenario; name the axis key that made it invalid. Collect the keys
  // each point's algorithm ignores (what simulate notes), per key and algorithm.
  std::map<std::pair<std::string, std::string>, std::size_t> ignored;  // (key, algorithm) -> points
  std::vector<std::string> load_notes;  // Scenario::notes of any point, once each
  std::vector<std::size_t> axis_key_ignored(axis_keys.size(), 0);
  std::vector<std::set<std::string>> axis_key_algorithms(axis_keys.size());
  const auto covers = [](const std::string& ignored_key, const std::string& key) {
    return key == ignored_key || key.rfind(ignored_key + ".", 0) == 0;
  };
  std::vector<std::filesystem::path> inputs;  // every file the points read, once each, in order
  const auto note_inputs = [&](const Scenario& s) {
    for (const auto& f : s.inputs) {
      const std::filesystem::path abs = std::filesystem::absolute(f).lexically_normal();
      if (std::find(inputs.begin(), inputs.end(), abs) == inputs.end()) inputs.push_back(abs);
    }
  };
  note_inputs(base);
  for (std::size_t p = 0; p < spec.point_count(); ++p) {
    try {
      const Scenario point = spec.point_scenario(p);
      note_inputs(point);
      const std::string algorithm = to_string(point.taxis.algorithm);
      for (const auto& key : point.taxis.ignored) ++ignored[{key, algorithm}];
      for (const auto& note : point.notes)
        if (std::find(load_notes.begin(), load_notes.end(), note) == load_notes.end()) load_notes.push_back(note);
      for (std::size_t k = 0; k < axis_keys.size(); ++k)
        for (const auto& key : point.taxis.ignored)
          if (covers(key, axis_keys[k].key)) {
            ++axis_key_ignored[k];
            axis_key_algorithms[k].insert(algorithm);
            break;
          }
    } catch (const ConfigError& e) {
      std::string overrides;
      for (const auto& o : spec.point_overrides(p))
        overrides += (overrides.empty() ? "" : ", ") + o.path + "=" + o.value;
      throw ConfigError(file, 0, e.key(),
                        e.reason() + " (at point " + std::to_string(p) + ": " + overrides + "; " + e.file() + ")");
    }
  }
  // An axis that no point uses gives identical points and a flat curve: refuse it.
  for (std::size_t k = 0; k < axis_keys.size(); ++k)
    if (axis_key_ignored[k] == spec.point_count()) {
      std::string algorithms;
      for (const auto& a : axis_key_algorithms[k]) algorithms += (algorithms.empty() ? "" : ", ") + a;
      throw ConfigError(axis_keys[k].file, axis_keys[k].line, axis_keys[k].key_path,
                        axis_keys[k].key + " is ignored by every point (taxis.algorithm=" + algorithms +
                            "): its values would give identical points; sweep it with an algorithm that uses it");
    }
  for (const auto& f : inputs) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw ConfigError(f.string(), 0, "<file>", "cannot read a file the sweep's scenario reads");
    std::stringstream bytes;
    bytes << in.rdbuf();
    spec.inputs.push_back({f, sha256_hex(bytes.str())});
  }
  spec.notes = load_notes;
  for (const auto& [key_algorithm, points] : ignored) {
    std::string note = key_algorithm.first + " is ignored by taxis.algorithm=" + key_algorithm.second;
    if (points < spec.point_count())
      note += " (at " + std::to_string(points) + " of " + std::to_string(spec.point_count()) + " points)";
    spec.notes.push_back(std::move(note));
  }
  return spec;
}

SweepSpec load_sweep_spec(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "<file>", "cannot open sweep spec");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_sweep_spec(ss.str(), file.string());
}

}  // namespace rftaxis::experiment
