#pragma once
// Measured radio surveys as tidy CSV (docs/calibrate.md): one row per reading,
//   x_m,y_m[,z_m],node,rssi_dbm[,time_s]
// with a header naming the columns (in any order); a reading that was not received is simply
// absent. And node positions as CSV: node,x_m,y_m[,z_m].
//
// Rules (each broken one is a ConfigError "FILE:LINE: COLUMN: REASON", exit 2 in the CLI):
//  - the header must name every required column once, and nothing else;
//  - every row has as many cells as the header; numbers are decimal (std::from_chars), finite;
//    positions within +-1e6 m, rssi_dbm in [-200, 50] dBm, time_s finite;
//  - node names are 1-64 characters of [A-Za-z0-9_.:+-];
//  - with time_s: one node read twice at one time stamp is a duplicate. (Without time_s, two equal
//    rows are two readings at one place, which a robot standing still takes: not an error.)
// Counted skips, not errors: an empty rssi_dbm cell (a wide table turned tidy keeps the missed
// reading's row: it is a missing reading), blank lines and lines starting with '#'.
// Also accepted: a UTF-8 byte-order mark, CRLF line ends, spaces around cells.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rftaxis/core/vec.hpp"

namespace rftaxis::io {

struct SurveyCsvRow {
  Vec3 position = Vec3::Zero();  ///< [m]; z = 0 without a z_m column
  std::uint32_t node = 0;        ///< index into SurveyCsv::nodes
  double rssi_dbm = 0.0;
  double time_s = 0.0;           ///< 0 without a time_s column
  int line = 0;                  ///< 1-based line in the file
};

struct SurveyCsv {
  std::string file;
  bool has_z = false, has_time = false;
  std::vector<std::string> nodes;  ///< node names, in order of first appearance
  std::vector<SurveyCsvRow> rows;  ///< in file order
  std::size_t skipped_empty_rssi = 0;   ///< rows whose rssi_dbm cell was empty
  std::size_t skipped_lines = 0;        ///< blank and comment lines
  std::vector<std::size_t> readings_per_node() const;
};

/// Parses survey CSV text; `name` names it in errors. The fuzz target's entry point.
SurveyCsv parse_survey_csv(std::string_view text, const std::string& name);
/// Reads a survey CSV file.
SurveyCsv read_survey_csv(const std::filesystem::path& file);

struct NodePosition {
  std::string name;
  Vec3 position = Vec3::Zero();
  int line = 0;
};
/// node,x_m,y_m[,z_m] (header required; same number rules; names unique).
std::vector<NodePosition> parse_node_positions_csv(std::string_view text, const std::string& name);
std::vector<NodePosition> read_node_positions_csv(const std::filesystem::path& file);

/// Whether `name` is a valid node name (the rule above).
bool valid_node_name(std::string_view name);

}  // namespace rftaxis::io
