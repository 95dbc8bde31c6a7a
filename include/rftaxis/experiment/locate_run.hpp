#pragma once
// Running the node belief (locate/) on recorded drives and on drives simulated in a scenario's worlds:
// what `rftaxis locate`, its Python binding and the calibration check of docs/locate.md share.
//
// What the belief is given, and only that (docs/ARCHITECTURE.md, "What the robot knows"): the readings,
// the robot's own position estimate for each, the floor plan's geometry (bounds, walls, map), the
// robot's priors. Never a node's position, a path-loss parameter, a wall's loss or the field.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/io/survey_csv.hpp"
#include "rftaxis/locate/belief.hpp"

namespace rftaxis::experiment {

/// The floor plan a belief is built over: where the node may be, and the walls the rays cross.
struct LocateFloor {
  Vec2 min_m = Vec2::Zero(), max_m = Vec2::Zero();  ///< the grid's extent [m]
  std::vector<locate::WallSegment> walls;
  std::string source;  ///< what it came from (messages)
};

/// A scenario's floor plan: world.bounds, its walls (one wall each) and its map's occupied runs (world/grid_edges:
/// one half wall per edge). Not its nodes, wall losses or radio. Throws ConfigError when the map does not cover the
/// bounds.
LocateFloor locate_floor(const Scenario& scenario);
/// No floor plan: the readings' extent plus margin_m on every side, no walls.
LocateFloor locate_floor_from_extent(const std::vector<Vec3>& positions, double margin_m);
/// The grid of a floor at a resolution (cells cover [min, max] at least).
world::GridGeometry locate_grid(const LocateFloor& floor, double grid_m);

/// A recorded drive's readings of one node, in path order (time order when the survey has times;
/// calibrate::make_survey's stops and path length).
struct DriveReadings {
  std::string name;
  std::vector<locate::PathReading> readings;
  int first_line = 0;  ///< the survey line of its first reading (messages)
};
std::vector<DriveReadings> drive_readings(const io::SurveyCsv& csv);

/// The baseline: the log-distance law fitted with the node's position free, isotropic, no walls, the node in
/// the receivers' plane (least squares over the grid's cell centres, with (P0, n) by OLS at each).
struct FreeFit {
  Vec2 position_m = Vec2::Zero();
  double p0_dbm = 0.0, exponent = 0.0, rmse_db = 0.0;
};
FreeFit free_log_distance_fit(const world::GridGeometry& grid, const std::vector<locate::PathReading>& readings,
                              const locate::LocateOptions& options);

/// One node located from one drive.
struct NodeLocation {
  std::string name;
  std::size_t readings = 0, bins = 0;
  double path_m = 0.0;
  locate::Posterior posterior;
  Vec3 estimate_m = Vec3::Zero();  ///< posterior mean
  Vec3 map_m = Vec3::Zero();
  double height_mean_m = 0.0, height_sd_m = 0.0;
  locate::Posterior::Region r50, r90;
  double p_within_radius = 0.0;  ///< P(node within options.radius_m of the estimate)
  locate::RadioEstimate radio;   ///< the law's posterior at the MAP hypothesis
  FreeFit baseline;
  /// The first k metres of the drive: error (with truth) and 90 % radius against path used.
  struct CurvePoint {
    double path_m = 0.0, r90_m = 0.0, error_m = -1.0;  ///< error < 0: no truth
    bool inside_90 = false;
  };
  std::vector<CurvePoint> curve;
};

/// Locates one node: bins the readings (path order), builds the belief over the floor, summarises it.
/// `truth` (scoring only, never seen by the belief) fills the curve's errors; curve_step_m > 0 adds a point
/// every curve_step_m of path (0: no curve).
NodeLocation locate_node(const std::string& name, const std::vector<locate::PathReading>& readings,
                         double reference_z_m, const LocateFloor& floor, const locate::LocateOptions& options,
                         const std::optional<Vec2>& truth = std::nullopt, double curve_step_m = 0.0);

/// `rftaxis locate SURVEY`: every chosen node of a recorded drive located over a floor.
struct LocateRequest {
  std::filesystem::path survey;
  std::optional<Scenario> scenario;             ///< the floor plan (bounds, walls, map); never its nodes
  std::optional<std::array<double, 4>> bounds;  ///< x0, y0, x1, y1 [m]: overrides the scenario's
  double margin_m = 3.0;                        ///< no scenario, no bounds: the drive's extent + this
  std::vector<std::string> nodes;               ///< empty: every node of the survey
  std::optional<std::filesystem::path> truth;   ///< node,x_m,y_m[,z_m]: scoring only
  locate::LocateOptions options;
  double curve_step_m = 2.0;
};
/// The fewest readings a node may have.
inline constexpr std::size_t kMinLocateReadings = 10;
struct LocateReport {
  LocateFloor floor;
  std::vector<DriveReadings> drives;  ///< the chosen nodes' readings
  std::vector<NodeLocation> nodes;    ///< one per drive
  std::map<std::string, Vec3> truth;  ///< given positions
  nlohmann::json json;                ///< locate.json
};
/// Errors are ConfigError naming the file, flag or key: a node without readings (--node), a node with too
/// few (the survey's line), a grid over the memory limit (grid_m), a map that does not cover the bounds.
LocateReport run_locate(const LocateRequest& request);
/// One node's JSON object of locate.json.
nlohmann::json locate_json(const NodeLocation& node, const locate::LocateOptions& options,
                           const std::optional<Vec3>& truth);

/// A drive simulated in episode `index` of a scenario's worlds: a random walk of path_m through the floor
/// plan from the robot's start (a new heading every 2-6 m and at every contact), a packet from the sought
/// node every speed / packet_rate metres, through the scenario's measurement model. Positions are the
/// robot's dead reckoning (the true path plus a random walk of robot.motor_noise per sqrt(m)).
struct SimulatedDrive {
  std::vector<locate::PathReading> readings;
  std::vector<Vec3> true_path;  ///< one per packet sent (lost ones included)
  Vec3 node_m = Vec3::Zero();   ///< the node's true position (with its height: antenna_position)
};
/// Where the sought node is in a simulated drive: the scenario's own node, or one drawn per episode (from
/// the episode's kChannel stream) uniformly over world.bounds, at a height uniform in [0, max_height_m]
/// above the robot's antenna with a cos^q pattern, q uniform in [0, max_pattern_exponent].
struct NodeDraw {
  bool random = false;
  double max_height_m = 2.5;
  double max_pattern_exponent = 4.0;
};
SimulatedDrive simulate_drive(const Scenario& scenario, std::uint64_t index, double path_m, const NodeDraw& draw = {});

/// The honesty check of a scenario's worlds: `episodes` simulated drives, each located; per drive the error
/// and whether the truth lies in the 50 % and 90 % regions.
struct LocateCheckRow {
  std::uint64_t episode = 0;
  double error_m = 0.0, baseline_error_m = 0.0, r50_m = 0.0, r90_m = 0.0, p_within_radius = 0.0;
  bool inside_50 = false, inside_90 = false, within_radius = false;
  std::size_t readings = 0, bins = 0;
};
std::vector<LocateCheckRow> locate_check(const Scenario& scenario, std::uint64_t first_episode, std::size_t episodes,
                                         double path_m, const NodeDraw& draw, const locate::LocateOptions& options);

}  // namespace rftaxis::experiment
