#pragma once
// Monte Carlo evaluation of a scenario: N independent episodes, each with its own environment
// realisation and noise derived from the master seed and the episode index (common random numbers
// across algorithms: episode k of two algorithms sees the same world). Episodes run on T threads;
// results are consumed in index order, so statistics and outputs are bit-identical for any T, and
// memory stays bounded whatever N (a bounded reorder window and streaming statistics).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <optional>
#include <utility>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"
#include "rftaxis/experiment/statistics.hpp"
#include "rftaxis/locate/belief.hpp"
#include "rftaxis/seek/episode.hpp"
#include "rftaxis/seek/objective.hpp"
#include "rftaxis/world/floor_plan.hpp"
#include "rftaxis/world/grid_planner.hpp"

namespace rftaxis::experiment {

/// One episode, scored against the truth.
struct EpisodeResult {
  std::uint64_t index = 0, seed = 0;
  bool success = false;         ///< final position within success_radius_m of the optimum
  double final_error_m = 0.0;   ///< |final true position - optimum|
  double estimate_error_m = 0.0;///< |reported estimate (mapped by local odometry) - optimum|
  double path_length_m = 0.0;   ///< true distance moved
  double straight_m = 0.0;      ///< |start - optimum|
  /// The shortest obstacle-free path from the start to within success_radius_m of the optimum, on
  /// the navigation grid (Floor::planner; inf when there is none): what path and reach ratios are
  /// measured against.
  double geodesic_m = 0.0;
  long contacts = 0;            ///< moves the world stopped (the simulator's count)
  long wall_crossings = 0;      ///< true path segments crossing a blocking barrier: 0 unless a bug
  double success_radius_m = 1.0;
  double reach_path_m = std::numeric_limits<double>::infinity();  ///< path until first within radius
  long packets = 0;             ///< packets the algorithm consumed
  double time_s = 0.0;
  int iterations = 0, holds = 0;
  bool arrived = false;          ///< the robot declared it is there (continuous: arrival; SA: stopping rule)
  double uncertainty_m = 0.0;    ///< continuous: its uncertainty radius
  int rejected_peaks = 0;        ///< continuous: peaks its check rejected (escapes)
  double noise_sigma_db = std::numeric_limits<double>::quiet_NaN();  ///< gains: calibrate: the robot's own noise estimate
  double sweep_noise_sigma_db = std::numeric_limits<double>::quiet_NaN();  ///< ... and along its sweeps
  /// gains: calibrate: |g0| could not be estimated at the start, so 1 dB/m was assumed
  /// (seek::EpisodeSummary::gain_fallback).
  bool gain_fallback = false;
  /// Noise-free steepest ascent of the large-scale field from the start reaches the optimum (the
  /// world has no local peak trapping a perfect local taxis): seek::large_scale_ascent.
  bool ascent_reaches = false;
  double ascent_reach_path_m = std::numeric_limits<double>::infinity();  ///< that ascent's reach path
  std::string termination;
  double path_ratio() const { return geodesic_m > 0 ? path_length_m / geodesic_m : 0.0; }
  double reach_ratio() const { return geodesic_m > 0 ? reach_path_m / geodesic_m : 0.0; }
  /// The reach ratio of a pass the robot itself noticed: its whole path over the straight distance
  /// when it declared it was there (continuous: arrival; SA: the stopping rule) and was right
  /// (success); inf otherwise (it never noticed, or was wrong). Against the geodesic, as all ratios.
  double noticed_reach_ratio() const {
    return arrived && success ? path_ratio() : std::numeric_limits<double>::infinity();
  }
  /// The reach ratio of a perfect gradient follower in this world (inf where it is trapped).
  double ascent_reach_ratio() const { return geodesic_m > 0 ? ascent_reach_path_m / geodesic_m : 0.0; }
};

/// A full trace of one episode, for --trajectory and pictures.
struct Trace {
  struct Move {
    double time_s;
    Vec3 true_position, odometry;
  };
  struct Iterate {
    int k;
    Vec3 odometry, true_position;  ///< believed iterate; where the robot really was then
  };
  struct Sample {
    double time_s;
    std::uint32_t node;
    double rssi_dbm;
    Vec3 odometry;
    Vec3 true_position;  ///< where the antenna really was (the simulator's truth, for analysis)
  };
  std::vector<Move> moves;
  std::vector<Iterate> iterates;
  std::vector<Sample> samples;
  std::vector<Vec3> contacts;  ///< true positions where a move was stopped
  /// search: the final belief (map frame = the robot's start pose + odometry), and each decision.
  std::optional<locate::Posterior> belief;
  std::vector<seek::SearchDecision> decisions;
  /// search: keep the belief each decision was made on (belief_frames[k] for decisions[k]).
  bool keep_belief_frames = false;
  std::vector<locate::Posterior> belief_frames;
  Vec3 optimum = Vec3::Zero();
  Vec3 estimate_true = Vec3::Zero();
};

/// What every episode of a scenario shares: the floor plan the robot meets and the navigation grid
/// over it (its blocked cells inflated by the robot's radius plus kNavigationMargin_m).
struct Floor {
  world::FloorPlan plan;
  world::GridPlanner planner;
  /// planner.geodesic_to_disc_m from robot.start to within success_radius_m of each seek node
  /// (make_floor checks them): the episodes' geodesic metric, where their optimum is that node.
  std::vector<std::pair<Vec2, std::optional<double>>> seek_geodesics_m;
  /// taxis.algorithm search: the belief's grid and the floor plan's walls the robot knows
  /// (locate_floor: world.bounds, world.walls, world.map's occupied runs).
  world::GridGeometry search_grid;
  std::vector<locate::WallSegment> search_walls;
};
/// The navigation grid's clearance beyond the robot's radius [m] (covers the grid's own
/// discretisation, half a cell diagonal, plus a little odometry drift).
inline constexpr double kNavigationMargin_m = 0.1;
/// Builds it (grid at the map's resolution, or 0.1 m). Throws ConfigError (key robot.start /
/// nodes[i].position) when no free path leads from the start to within success_radius_m of a
/// seek node.
std::shared_ptr<const Floor> make_floor(const Scenario& scenario);

/// The seed of episode `index` under master seed `seed`.
std::uint64_t episode_seed(std::uint64_t master_seed, std::uint64_t index);
/// The seed of one component's sub-stream (channel, motor, sensor, ...) in episode `index`.
std::uint64_t episode_stream_seed(std::uint64_t master_seed, std::uint64_t index, Stream stream);
/// The world (channel realisation) of episode `index`: what every algorithm sees there. Every
/// figure, `field` output and episode of a seed and index comes from this one function.
radio::Channel episode_channel(const Scenario& scenario, std::uint64_t master_seed, std::uint64_t index);
/// The scenario's objective over that channel's node indices.
seek::Objective make_objective(const Scenario& scenario, const radio::Channel& channel);
/// The episode options of the scenario's taxis and robot sections (the channel gives the
/// wavelength): what run_scenario_episode runs, and what a hardware adapter (apps/ros) runs.
seek::EpisodeOptions episode_options(const Scenario& scenario, const radio::Channel& channel);

/// Runs one episode of the scenario (environment and noise from episode_seed). Thread-safe.
/// `floor`: the scenario's (make_floor), built here when null.
EpisodeResult run_scenario_episode(const Scenario& scenario, std::uint64_t master_seed, std::uint64_t index,
                                   Trace* trace = nullptr, const Floor* floor = nullptr);

/// Streaming summary of a Monte Carlo run.
struct MonteCarloSummary {
  std::uint64_t runs = 0, successes = 0;
  std::uint64_t arrivals = 0, false_arrivals = 0;  ///< declared arrivals; those with estimate error > radius
  std::uint64_t estimates_within_half = 0;  ///< reported estimate within half the success radius
  std::uint64_t ascent_reaches = 0;         ///< worlds where a perfect local ascent reaches the optimum
  double fraction(std::uint64_t n) const { return runs ? static_cast<double>(n) / static_cast<double>(runs) : 0.0; }
  Quantiles final_error_m, estimate_error_m, path_length_m, path_ratio, reach_ratio, packets, time_s;
  Quantiles noticed_reach_ratio;  ///< EpisodeResult::noticed_reach_ratio
  Quantiles geodesic_m, contacts;
  std::uint64_t wall_crossings = 0;  ///< summed over episodes (must be 0)
  Quantiles ascent_reach_ratio;  ///< of the noise-free steepest ascent (inf where trapped)
  double success_rate() const { return runs ? static_cast<double>(successes) / static_cast<double>(runs) : 0.0; }
  void add(const EpisodeResult& r);
};

struct MonteCarloOptions {
  std::uint64_t runs = 100;
  std::uint64_t seed = 1;
  int threads = 1;
  /// Called for every episode, in index order, on the calling thread (stream results out here).
  std::function<void(const EpisodeResult&)> on_result;
  /// Called now and then with (done, total) on the calling thread.
  std::function<void(std::uint64_t, std::uint64_t)> on_progress;
};

MonteCarloSummary run_monte_carlo(const Scenario& scenario, const MonteCarloOptions& options);

}  // namespace rftaxis::experiment
