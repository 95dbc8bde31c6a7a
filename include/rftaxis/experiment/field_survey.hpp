#pragma once
// Sampling the radio field of a scenario at chosen points: along a line, on a grid, or at listed
// points. For each point and node: the large-scale mean, what the antenna sees (with fading) and,
// optionally, one simulated driver reading.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/radio/channel.hpp"

namespace rftaxis::experiment {

struct FieldRow {
  Vec3 position = Vec3::Zero();
  std::uint32_t node = 0;
  double mean_dbm = 0.0;      ///< path loss + walls + shadowing
  double received_dbm = 0.0;  ///< + small-scale fading (the true field at the antenna)
  std::optional<double> measured_dbm;  ///< one packet's reading; nullopt if lost
};

/// Points from a to b (inclusive) every spacing_m.
std::vector<Vec3> line_points(const Vec3& a, const Vec3& b, double spacing_m);
/// Cell centres of a grid over the world bounds at height z (3D), spacing resolution_m.
std::vector<Vec3> grid_points(const WorldSpec& world, double resolution_m, double z_m, int* nx, int* ny);
/// Reads a CSV with header x,y[,z] (or x_m,y_m[,z_m]); throws ConfigError naming file and line.
std::vector<Vec3> read_points_csv(const std::filesystem::path& file, int dims);

/// Samples the given nodes at every point. `measure` draws one packet per row from `sensor_seed`.
std::vector<FieldRow> survey(const radio::Channel& channel, const radio::MeasurementSpec& measurement,
                             const std::vector<Vec3>& points, const std::vector<std::uint32_t>& nodes,
                             bool measure, std::uint64_t sensor_seed);

/// The shortest decimal text that reads back as exactly `value` (std::to_chars): CSV numbers that
/// lose nothing, so a field output can be compared with an episode's readings to the last bit.
std::string round_trip(double value);

/// CSV with header x_m,y_m[,z_m],node,mean_dbm,received_dbm[,measured_dbm] (empty = lost), every
/// number in round_trip() form.
void write_csv(std::ostream& out, const radio::Channel& channel, const std::vector<FieldRow>& rows, int dims,
               bool measured);

/// Centred moving average of y over a window of window_m along the abscissa s (same length).
std::vector<double> moving_average(const std::vector<double>& s, const std::vector<double>& y, double window_m);

}  // namespace rftaxis::experiment
