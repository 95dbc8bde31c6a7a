// Tidy survey CSV and node-position CSV (rftaxis/io/survey_csv.hpp).
#include "rftaxis/io/survey_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "rftaxis/core/error.hpp"

namespace rftaxis::io {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// Shown in messages: at most 40 characters, control bytes escaped.
std::string shown(std::string_view s) {
  std::string out;
  for (const char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", u);
      out += b;
    } else {
      out += c;
    }
  }
  return s.size() > 40 ? out + "..." : out;
}

/// Splits a text into lines (LF; a CR before it is trimmed with the cells).
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) {
      line = text_.substr(pos_);
      pos_ = text_.size();
    } else {
      line = text_.substr(pos_, end - pos_);
      pos_ = end + 1;
    }
    ++number_;
    return true;
  }
  int number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool skippable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

/// The header's columns: each known name once; returns name -> cell index.
std::map<std::string, std::size_t> read_header(const std::vector<std::string_view>& cells, const std::string& file,
                                               int line, const std::vector<std::string>& required,
                                               const std::vector<std::string>& optional) {
  std::map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string c(cells[i]);
    bool known = false;
    for (const auto& k : required) known = known || k == c;
    for (const auto& k : optional) known = known || k == c;
    if (c.empty()) throw ConfigError(file, line, "<header>", "column " + std::to_string(i + 1) + " has no name");
    if (!known) {
      std::string expected;
      for (const auto& k : required) expected += (expected.empty() ? "" : ",") + k;
      for (const auto& k : optional) expected += ",[" + k + "]";
      throw ConfigError(file, line, shown(c), "unknown column (expected " + expected + ")");
    }
    if (!at.emplace(c, i).second) throw ConfigError(file, line, c, "column named twice");
  }
  for (const auto& k : required)
    if (!at.count(k)) throw ConfigError(file, line, k, "required column is missing");
  return at;
}

double number(std::string_view cell, const std::string& file, int line, const std::string& column) {
  if (cell.empty()) throw ConfigError(file, line, column, "empty cell");
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec == std::errc::result_out_of_range) throw ConfigError(file, line, column, "number out of range: '" + shown(cell) + "'");
  if (ec != std::errc() || end != cell.data() + cell.size())
    throw ConfigError(file, line, column, "not a number: '" + shown(cell) + "'");
  if (!std::isfinite(v)) throw ConfigError(file, line, column, "must be finite, got '" + shown(cell) + "'");
  return v;
}

double coordinate(std::string_view cell, const std::string& file, int line, const std::string& column) {
  const double v = number(cell, file, line, column);
  if (std::abs(v) > 1e6) throw ConfigError(file, line, column, "must be within +-1e6 m, got " + shown(cell));
  return v;
}

std::string node_name(std::string_view cell, const std::string& file, int line, const std::string& column) {
  if (cell.empty()) throw ConfigError(file, line, column, "empty node name");
  if (!valid_node_name(cell))
    throw ConfigError(file, line, column, "node name '" + shown(cell) + "' must be 1-64 characters of [A-Za-z0-9_.:+-]");
  return std::string(cell);
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string(), 0, "<file>", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

bool valid_node_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == ':' || c == '+' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::vector<std::size_t> SurveyCsv::readings_per_node() const {
  std::vector<std::size_t> n(nodes.size(), 0);
  for (const auto& r : rows) ++n[r.node];
  return n;
}

SurveyCsv parse_survey_csv(std::string_view text, const std::string& name) {
  SurveyCsv out;
  out.file = name;
  Lines lines(text);
  std::string_view line;
  bool header_read = false;
  std::map<std::string, std::size_t> col;
  std::size_t ncols = 0;
  std::unordered_map<std::string, std::uint32_t> node_index;
  // (node, time bits) -> line, for the duplicate check
  std::map<std::pair<std::uint32_t, double>, int> seen;
  while (lines.next(line)) {
    const int ln = lines.number();
    if (skippable(line)) {
      ++out.skipped_lines;
      continue;
    }
    const auto cells = split(line);
    if (!header_read) {
      col = read_header(cells, name, ln, {"x_m", "y_m", "node", "rssi_dbm"}, {"z_m", "time_s"});
      out.has_z = col.count("z_m") > 0;
      out.has_time = col.count("time_s") > 0;
      ncols = cells.size();
      header_read = true;
      continue;
    }
    if (cells.size() != ncols)
      throw ConfigError(name, ln, "<row>", "expected " + std::to_string(ncols) + " cells as the header has, got " +
                                               std::to_string(cells.size()));
    const std::string_view rssi = cells[col["rssi_dbm"]];
    if (rssi.empty()) {
      ++out.skipped_empty_rssi;
      continue;
    }
    SurveyCsvRow r;
    r.line = ln;
    r.position.x() = coordinate(cells[col["x_m"]], name, ln, "x_m");
    r.position.y() = coordinate(cells[col["y_m"]], name, ln, "y_m");
    if (out.has_z) r.position.z() = coordinate(cells[col["z_m"]], name, ln, "z_m");
    const std::string node = node_name(cells[col["node"]], name, ln, "node");
    r.rssi_dbm = number(rssi, name, ln, "rssi_dbm");
    if (r.rssi_dbm < -200.0 || r.rssi_dbm > 50.0)
      throw ConfigError(name, ln, "rssi_dbm", "must be in [-200, 50] dBm, got " + shown(rssi));
    if (out.has_time) r.time_s = number(cells[col["time_s"]], name, ln, "time_s");
    const auto [it, added] = node_index.emplace(node, static_cast<std::uint32_t>(out.nodes.size()));
    if (added) out.nodes.push_back(node);
    r.node = it->second;
    if (out.has_time) {
      const auto [prev, fresh] = seen.emplace(std::make_pair(r.node, r.time_s), ln);
      if (!fresh)
        throw ConfigError(name, ln, "time_s", "duplicate row: node '" + node + "' at time_s " + std::string(cells[col["time_s"]]) +
                                                  " is also on line " + std::to_string(prev->second));
    }
    out.rows.push_back(r);
  }
  if (!header_read) throw ConfigError(name, lines.number(), "<header>", "no header line (x_m,y_m[,z_m],node,rssi_dbm[,time_s])");
  if (out.rows.empty()) throw ConfigError(name, lines.number(), "rssi_dbm", "the survey has no readings");
  return out;
}

SurveyCsv read_survey_csv(const std::filesystem::path& file) { return parse_survey_csv(read_text(file), file.string()); }

std::vector<NodePosition> parse_node_positions_csv(std::string_view text, const std::string& name) {
  Lines lines(text);
  std::string_view line;
  bool header_read = false;
  std::map<std::string, std::size_t> col;
  std::size_t ncols = 0;
  std::vector<NodePosition> out;
  while (lines.next(line)) {
    const int ln = lines.number();
    if (skippable(line)) continue;
    const auto cells = split(line);
    if (!header_read) {
      col = read_header(cells, name, ln, {"node", "x_m", "y_m"}, {"z_m"});
      ncols = cells.size();
      header_read = true;
      continue;
    }
    if (cells.size() != ncols)
      throw ConfigError(name, ln, "<row>", "expected " + std::to_string(ncols) + " cells as the header has, got " +
                                               std::to_string(cells.size()));
    NodePosition n;
    n.line = ln;
    n.name = node_name(cells[col["node"]], name, ln, "node");
    n.position.x() = coordinate(cells[col["x_m"]], name, ln, "x_m");
    n.position.y() = coordinate(cells[col["y_m"]], name, ln, "y_m");
    if (col.count("z_m")) n.position.z() = coordinate(cells[col["z_m"]], name, ln, "z_m");
    for (const auto& other : out)
      if (other.name == n.name)
        throw ConfigError(name, ln, "node", "node '" + n.name + "' is also on line " + std::to_string(other.line));
    out.push_back(n);
  }
  if (!header_read) throw ConfigError(name, lines.number(), "<header>", "no header line (node,x_m,y_m[,z_m])");
  if (out.empty()) throw ConfigError(name, lines.number(), "node", "no node positions");
  return out;
}

std::vector<NodePosition> read_node_positions_csv(const std::filesystem::path& file) {
  return parse_node_positions_csv(read_text(file), file.string());
}

}  // namespace rftaxis::io
