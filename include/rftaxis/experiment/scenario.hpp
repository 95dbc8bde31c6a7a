#pragma once
// A scenario: one YAML file describing the world, the radio, the nodes, the robot, the taxis
// algorithm and the objective (docs/scenario-format.md). Plain data; load_scenario() validates it
// completely (unknown keys, wrong types, impossible values) and reports file, line, key and why.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/experiment/survey_field.hpp"
#include "rftaxis/radio/channel.hpp"
#include "rftaxis/world/floor_plan.hpp"
#include "rftaxis/world/grid.hpp"
#include "rftaxis/radio/measurement.hpp"

namespace rftaxis::experiment {

struct WorldSpec {
  int dimensions = 2;
  Vec3 bounds_min = Vec3::Zero();  ///< [m]; z ignored in 2D.
  Vec3 bounds_max = Vec3(30, 20, 0);
  /// The walls that block the robot (blocks_robot), world frame; with map_outline and the bounds,
  /// what the robot meets (experiment::make_floor_plan).
  std::vector<world::Barrier> barriers;
  std::vector<bool> wall_blocks;  ///< per radio wall (channel.walls): it blocks the robot
  /// world.map: the outline of the map's blocked (occupied or unknown) cells, as barriers.
  std::vector<world::Barrier> map_outline;
  std::string map_file;            ///< world.map as given (empty: none)
  double map_resolution_m = 0.0;   ///< its cell size (0: no map)
  double map_loss_db = 0.0;        ///< world.map_loss_db
  std::shared_ptr<const world::OccupancyGrid> map_grid;  ///< the map read (null: none)
  bool contains(const Vec3& p) const;
  Vec3 clamp(const Vec3& p) const;
};

struct RobotSpec {
  enum class Platform { kGround, kFlying };
  Platform platform = Platform::kGround;
  Vec3 start = Vec3(2, 2, 0);
  double speed_mps = 0.5;
  /// Motor noise: std. dev. of the position error per sqrt(metre moved) [m/sqrt(m)] (random walk).
  double motor_noise = 0.02;
  /// Odometry heading error per sqrt(metre moved) [rad/sqrt(m)] (random walk; 0: the heading never drifts).
  double heading_noise_rad = 0.0;
  /// Flying only: std. dev. of hover position jitter around the commanded point, per axis [m].
  double hover_jitter_m = 0.0;
  /// The robot's footprint: a disc of this radius (a vertical cylinder of radius and half-height
  /// r in 3D) that no obstacle may enter [m].
  double radius_m = 0.2;
};

struct GainsSpec {
  bool calibrate = false;  ///< Spall's calibration instead of hand-set a and h.
  double a = 2.0, A = 5.0, alpha = 0.602, h = 0.5, gamma = 0.101;
  double first_step_m = 1.0;  ///< Calibration: desired length of the first step.
};

struct ChemotaxisSpec {
  double run_length_m = 0.5;  ///< Length of one run segment between readings.
  double hysteresis_db = 0.0; ///< Tumble only when the signal drops by more than this.
  int packets = 5;            ///< Packets averaged per reading.
};

struct ContinuousSpec {
  double window_m = 6.0;       ///< Sliding window of path length used for the plane fit.
  double weave_amplitude_m = 0.2;  ///< lateral excitation (docs/continuous.md, "The weave")
  double weave_period_m = 6.0;  ///< chosen on tuning seeds 1000 and 2000 of three worlds (docs/continuous.md)
  double max_turn_rate_radps = 1.0;
  double arrival_radius_m = 0.5;
  /// Peak check (seek only): a node's RSSI drops this much from its orbit to 2-4 m around it.
  double min_prominence_db = 6.0;
  double escape_m = 8.0;  ///< straight leg after a rejected peak (and after leaving a wall)
  double prominence_radius_m = 4.0;  ///< R of the peak check's ring (seek::ContinuousOptions)
  double follow_limit_m = 20.0;      ///< boundary following longer than this leaves the wall
  /// seek: the estimate is the log-distance fit around the accepted peak (false: the orbit's centroid)
  bool fit_peak = true;
  /// The peak fit's near-field core radii [m]: the robot's own assumption (seek::PeakFitOptions).
  std::vector<double> peak_core_radii_m = {0.25, 0.5, 1.0, 2.0};
  bool tracked_fit = false;  ///< one IRLS pass per control step (seek::ContinuousOptions::tracked_fit)
  /// The window fit stops its IRLS passes once one moves the gradient by less than this many
  /// standard errors (seek::ContinuousOptions::fit_tolerance_se; 0: always three passes).
  double fit_tolerance_se = 0.1;
};

/// taxis.search (seek::SearchOptions; docs/search.md): the belief the robot keeps and how it plans.
struct SearchSpec {
  double level = 0.9;         ///< declare when P(node within radius_m of the robot) >= level
  double radius_m = 0.0;      ///< that radius [m] (0: success_radius_m, the task's own)
  double replan_m = 1.0;      ///< path between decisions
  double lookahead_m = 6.0;   ///< path of each candidate scored
  int hypotheses = 32;        ///< drawn from the belief per decision
  double ring_m = 3.0;        ///< exploration ring around the robot
  double nats_per_metre = 0.0;  ///< what a metre of expected approach is worth in nats of information
  double max_path_m = 300.0;  ///< give up after this much path (taxis.distance_budget_m, when set, wins)
  double grid_m = 0.2;        ///< the belief's cell
  double bin_m = 0.5;         ///< path per bin of readings
  double correlation_m = 0.5; ///< the residuals' assumed correlation distance (locate::LocateOptions)
  std::vector<double> heights_m = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};  ///< the node's height hypotheses
};

struct TaxisSpec {
  enum class Algorithm { kFdsa, kSpsa, kRdsa, kChemotaxis, kContinuous, kSearch };
  enum class Estimator { kCentralDifference, kLinearFit };
  Algorithm algorithm = Algorithm::kFdsa;
  Estimator estimator = Estimator::kCentralDifference;
  GainsSpec gains;
  double max_step_m = 2.0;
  int iterations = 60;
  int packets_per_probe = 5;    ///< n packets averaged at each probe point.
  int min_packets = 2;          ///< Fewer usable packets at a probe -> hold and re-measure.
  bool average_iterates = false;
  double time_budget_s = 0.0;      ///< 0 = none.
  double distance_budget_m = 0.0;  ///< 0 = none.
  /// SA stopping rule (fdsa/spsa/rdsa): stop when the last stop_window steps drifted less than
  /// stop_drift_ratio of their path (optim::SaOptions). 0 = run all iterations.
  int stop_window = 0;
  double stop_drift_ratio = 0.5;
  ChemotaxisSpec chemotaxis;
  ContinuousSpec continuous;
  SearchSpec search;
  std::vector<std::string> ignored;  ///< Keys given that this algorithm does not use (noted on stderr).
};

struct ObjectiveSpec {
  enum class Kind { kSeek, kBridge };
  Kind kind = Kind::kSeek;
  std::vector<std::string> nodes;  ///< seek: one name; bridge: two.
};

struct Scenario {
  std::string source = "<built-in default>";  ///< File it was read from.
  std::uint64_t seed = 1;
  WorldSpec world;
  radio::ChannelSpec channel;        ///< world dims + walls + radio + nodes
  radio::MeasurementSpec measurement;
  RobotSpec robot;
  TaxisSpec taxis;
  ObjectiveSpec objective;
  double success_radius_m = 1.0;
  /// Where each node's position was given (file, 1-based line; 0 when not from the file), for
  /// errors found after parsing (make_floor: no free path to it).
  std::vector<std::pair<std::string, int>> node_position_at;
  std::optional<SurveyFieldSpec> survey;  ///< radio.survey (experiment/survey_field.hpp)
  std::vector<SurveyFieldNode> survey_nodes;  ///< what radio.survey fitted, per node it measured
  /// What the load decided without an error, to be said (the commands print "note: ..." with the
  /// ignored keys): a scenario node that radio.survey lacks keeps the synthetic model.
  std::vector<std::string> notes;
  /// Every file the load read besides the scenario's own YAML, in the order read: world.map's YAML
  /// and image, radio.survey's survey and node files (a sweep hashes them into its identity).
  std::vector<std::filesystem::path> inputs;
};

/// One `--set key.path=value` override; value is YAML (`[1, 2]`, `3.5`, `spsa`).
struct Override {
  std::string path;
  std::string value;
};
/// Parses "key.path=value"; throws ConfigError on a malformed string.
Override parse_override(const std::string& text);

/// Reads, overrides and validates a scenario. Throws rftaxis::ConfigError(file, line, key, reason).
Scenario load_scenario(const std::filesystem::path& file, const std::vector<Override>& overrides = {});
/// Same, from YAML text; `source` names it in errors. With a `survey_cache`, radio.survey's fields
/// come from it when an earlier load built the same ones (a sweep's points).
Scenario parse_scenario(const std::string& yaml, const std::string& source,
                        const std::vector<Override>& overrides = {}, SurveyFieldCache* survey_cache = nullptr);
/// The built-in default scenario (an office with walls, shadowing and multipath, ground robot).
Scenario default_scenario(const std::vector<Override>& overrides = {});
const std::string& default_scenario_yaml();

/// What blocks the scenario's robot: world.barriers and the bounds, met by a disc of robot.radius_m.
world::FloorPlan make_floor_plan(const Scenario& scenario);

std::string to_string(TaxisSpec::Algorithm a);
std::string to_string(TaxisSpec::Estimator e);

}  // namespace rftaxis::experiment
