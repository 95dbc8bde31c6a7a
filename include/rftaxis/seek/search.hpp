#pragma once
// Search (issue 24; docs/search.md): the robot keeps a belief over where the node is
// (locate::Belief: every bin of readings, the floor plan's walls, a radio law whose parameters it
// does not know), drives where that belief expects to learn most per metre, and declares arrival
// only when it is sure: when P(node within radius_m of where it stands) >= level.
//
// Each decision (every replan_m of path):
//  1. The posterior from every bin so far.
//  2. Arrival: the robot's own position holds the node within radius_m with probability >= level:
//     declare, stop.
//  3. Exploitation: the reachable point c* that maximises P(node within radius_m of c*) (the
//     belief convolved with the disc, over the free cells the robot can reach; for a node inside a
//     wall that is the free side's nearest point). When P(c*) >= level, drive there.
//  4. Otherwise exploration: M hypotheses (cell, height) are drawn from the posterior, each with
//     its law's posterior mean; candidate goals are the hypotheses, points on a ring around the
//     robot and c*. Each candidate's path (the planner's geodesic from the robot's wavefront) is
//     sampled every bin_m up to lookahead_m, the readings each hypothesis predicts there are
//     compared, and the expected entropy reduction of the hypothesis set after those readings
//     (the expected log-likelihood ratio between hypotheses j and i is their KL divergence,
//     w sum_k (mu_jk - mu_ik)^2 / (2 sigma^2), w the belief's evidence weight) per metre is the
//     candidate's score. The best is driven for replan_m along the planner's path.
// The robot knows: its odometry, the packets it hears, the floor plan (grid, walls, costmap) and
// its start pose on it (SearchMap; as amcl is given an initial pose). Never the node or the field.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/locate/belief.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/seek/objective.hpp"
#include "rftaxis/world/grid_planner.hpp"

namespace rftaxis::seek {

struct SearchOptions {
  double level = 0.9;          ///< declare when P(node within radius_m of the robot) >= level
  double radius_m = 1.0;       ///< the radius of that statement (the task's success radius)
  double replan_m = 1.0;       ///< path driven between decisions [m]
  double lookahead_m = 6.0;    ///< path of each candidate scored [m]
  int hypotheses = 32;         ///< M: drawn from the belief per decision
  double ring_m = 3.0;         ///< exploration candidates on a ring of this radius around the robot [m]
  int ring_points = 8;         ///< of that ring
  /// What one metre of expected approach is worth in nats of expected information: a candidate's
  /// score is (gain + nats_per_metre * the drop of E|goal - node|) per metre of path.
  double nats_per_metre = 0.0;
  double max_path_m = 300.0;   ///< give up after this much odometry path [m]
  double time_budget_s = 0.0;  ///< 0 = none
  locate::LocateOptions belief = default_belief();
  /// The belief the search keeps: locate's defaults at a 0.2 m grid and 0.5 m bins (a decision
  /// every metre needs a posterior in milliseconds; see docs/search.md).
  static locate::LocateOptions default_belief();
  /// Throws ConfigError("taxis.search.KEY": reason).
  void validate() const;
};

/// What the robot knows of its floor, in the map frame.
struct SearchMap {
  world::GridGeometry grid;                 ///< where the node may be (the belief's grid)
  std::vector<locate::WallSegment> walls;   ///< the floor plan's walls (radio: W of the law)
  const world::GridPlanner* planner = nullptr;  ///< costmap with the robot's footprint inflated
  Vec3 map_from_odometry = Vec3::Zero();    ///< its start pose on the map (odometry zero)
  double reference_z_m = 0.0;               ///< its antenna height
};

/// One decision, for traces and figures.
struct SearchDecision {
  double path_m = 0.0;
  Vec2 position_m = Vec2::Zero();   ///< map frame
  Vec2 goal_m = Vec2::Zero();
  std::string kind;                 ///< "explore", "exploit", "arrive"
  double p_here = 0.0, p_best = 0.0;
  double score = 0.0;               ///< explore: expected nats per metre
};

struct SearchResult {
  bool arrived = false;
  VecN estimate;              ///< odometry frame: c*, the best reachable point
  double p_within = 0.0;      ///< P(node within radius_m of where the robot ended)
  double region90_radius_m = std::numeric_limits<double>::quiet_NaN();  ///< of the final 90 % region
  int decisions = 0, contacts = 0;
  long packets_used = 0;
  double time_s = 0.0, path_m = 0.0;
  std::string termination;    ///< "arrived", "budget"
  locate::Posterior posterior;  ///< the final belief
};

struct SearchObserver {
  std::function<void(const VecN& odometry)> on_position;
  std::function<void(const robot::RssiReading&, const VecN& odometry)> on_reading;
  std::function<void(const SearchDecision&, const locate::Posterior&)> on_decision;
};

/// Throws rftaxis::Error for a map without a planner.
SearchResult run_search(const SeekObjective& objective, const SearchOptions& options, const SearchMap& map,
                        robot::Drive& drive, robot::RssiSource& source, Rng& rng, const SearchObserver& observer = {});

}  // namespace rftaxis::seek
