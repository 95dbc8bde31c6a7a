#pragma once
// A measured survey, ready to fit: for each node, its position and its readings in path order.
// Positions are 3-D [m] (z = the receiver's height; 0 in a 2-D survey). The path order is the
// order of time_s when the survey has it, else the order of the file: it is what a block
// bootstrap along the path resamples (calibrate/intervals.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/io/survey_csv.hpp"

namespace rftaxis::calibrate {

struct Reading {
  Vec3 position = Vec3::Zero();  ///< where the receiver (or transmitter: links are reciprocal) was [m]
  double rssi_dbm = 0.0;
  /// Position in the survey path: the index of the survey stop this reading belongs to (readings
  /// of several nodes at one stop share it). Increasing along the path.
  std::uint64_t stop = 0;
  double path_m = 0.0;  ///< distance travelled along the path up to this stop [m] (horizontal)
  int line = 0;         ///< line of the survey file (1-based; 0: not from a file)
};

struct NodeSurvey {
  std::string name;
  Vec3 position = Vec3::Zero();  ///< the node's position [m]
  std::vector<Reading> readings;  ///< in path order
};

struct Survey {
  std::string source;  ///< the file it came from (for messages)
  std::vector<NodeSurvey> nodes;
  std::size_t stops = 0;          ///< distinct survey stops (path positions)
  double path_length_m = 0.0;     ///< total horizontal path length [m]
  std::size_t readings() const;
};

/// Distance from a node to a reading, clamped below at min_distance_m [m].
double node_distance_m(const NodeSurvey& node, const Reading& r, double min_distance_m);

/// Builds path order from readings given in file order with optional times: stops are runs of
/// consecutive rows at one position (the same x, y, z), or rows sharing one time stamp when
/// times are given; rows are ordered by time (stable) first. Used by io and tests alike.
struct RawReading {
  Vec3 position = Vec3::Zero();
  std::uint32_t node = 0;   ///< index into the names given to make_survey
  double rssi_dbm = 0.0;
  double time_s = 0.0;      ///< ignored unless has_time
  int line = 0;
};
Survey make_survey(const std::vector<RawReading>& rows, bool has_time, const std::vector<std::string>& names,
                   const std::vector<Vec3>& positions, const std::string& source);

/// The fewest readings a node may have for a fit (a stated minimum: with fewer, neither the law's
/// two parameters nor a semivariogram of 4+ lag bins can be told apart from noise).
inline constexpr std::size_t kMinReadingsPerNode = 30;

/// A survey CSV with node positions: every node of the survey needs a position, every node given
/// a position needs >= min_readings readings. Nodes keep the order of `positions`. Errors are
/// ConfigError: FILE:LINE: node: REASON (the survey's first line of that node, or the position's
/// source `positions_source`).
Survey make_survey(const io::SurveyCsv& csv, const std::vector<io::NodePosition>& positions,
                   const std::string& positions_source, std::size_t min_readings = kMinReadingsPerNode);

}  // namespace rftaxis::calibrate
