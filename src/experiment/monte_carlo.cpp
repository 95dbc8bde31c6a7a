#include "rftaxis/experiment/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>
#include <variant>

#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/field_survey.hpp"
#include "rftaxis/experiment/locate_run.hpp"
#include "rftaxis/robot/navigating_drive.hpp"
#include "rftaxis/robot/simulated_robot.hpp"
#include "rftaxis/world/costmap.hpp"
#include "rftaxis/seek/episode.hpp"

namespace rftaxis::experiment {

std::uint64_t episode_seed(std::uint64_t master_seed, std::uint64_t index) { return derive_seed(master_seed, index); }

std::uint64_t episode_stream_seed(std::uint64_t master_seed, std::uint64_t index, Stream stream) {
  return derive_seed(episode_seed(master_seed, index), stream);
}

radio::Channel episode_channel(const Scenario& s, std::uint64_t master_seed, std::uint64_t index) {
  return radio::Channel::realize(s.channel, episode_stream_seed(master_seed, index, Stream::kChannel));
}

std::shared_ptr<const Floor> make_floor(const Scenario& s) {
  world::FloorPlan plan = make_floor_plan(s);
  const double resolution = s.world.map_resolution_m > 0 ? s.world.map_resolution_m : 0.1;
  world::GridPlanner planner(world::make_costmap(plan, resolution, s.robot.radius_m + kNavigationMargin_m));
  auto floor = std::make_shared<Floor>(Floor{std::move(plan), std::move(planner), {}, {}, {}});
  if (s.taxis.algorithm == TaxisSpec::Algorithm::kSearch) {
    const LocateFloor known = locate_floor(s);
    floor->search_grid = locate_grid(known, s.taxis.search.grid_m);
    floor->search_walls = known.walls;
  }
  // Every seek node must be reachable: a path from the start to within the success radius.
  const Vec2 start = s.robot.start.head<2>();
  for (std::size_t i = 0; i < s.channel.nodes.size(); ++i) {
    const auto& node = s.channel.nodes[i];
    const bool sought = std::find(s.objective.nodes.begin(), s.objective.nodes.end(), node.name) !=
                        s.objective.nodes.end();
    if (!sought) continue;
    const auto geodesic = floor->planner.geodesic_to_disc_m(start, node.position.head<2>(), s.success_radius_m);
    floor->seek_geodesics_m.emplace_back(node.position.head<2>(), geodesic);
    if (!geodesic)
      throw ConfigError(i < s.node_position_at.size() ? s.node_position_at[i].first : s.source,
                        i < s.node_position_at.size() ? s.node_position_at[i].second : 0,
                        "nodes[" + std::to_string(i) + "].position",
                        "no free path for the robot (radius_m " + round_trip(s.robot.radius_m) + ") from robot.start (" +
                            round_trip(start.x()) + ", " + round_trip(start.y()) + ") to within success_radius_m of node '" +
                            node.name + "' at (" + round_trip(node.position.x()) + ", " +
                            round_trip(node.position.y()) + ")");
  }
  return floor;
}

seek::Objective make_objective(const Scenario& s, const radio::Channel& channel) {
  auto index = [&](const std::string& name) { return static_cast<std::uint32_t>(*channel.find_node(name)); };
  if (s.objective.kind == ObjectiveSpec::Kind::kSeek) return seek::SeekObjective{index(s.objective.nodes[0])};
  return seek::BridgeObjective{index(s.objective.nodes[0]), index(s.objective.nodes[1]), s.measurement.sensitivity_dbm};
}

seek::EpisodeOptions episode_options(const Scenario& s, const radio::Channel& channel) {
  seek::EpisodeOptions o;
  switch (s.taxis.algorithm) {
    case TaxisSpec::Algorithm::kSpsa: o.algorithm = seek::Algorithm::kSpsa; break;
    case TaxisSpec::Algorithm::kRdsa: o.algorithm = seek::Algorithm::kRdsa; break;
    case TaxisSpec::Algorithm::kChemotaxis: o.algorithm = seek::Algorithm::kChemotaxis; break;
    case TaxisSpec::Algorithm::kContinuous: o.algorithm = seek::Algorithm::kContinuous; break;
    case TaxisSpec::Algorithm::kSearch: o.algorithm = seek::Algorithm::kSearch; break;
    default: o.algorithm = seek::Algorithm::kFdsa; break;
  }
  o.linear_fit = s.taxis.estimator == TaxisSpec::Estimator::kLinearFit;
  const GainsSpec& g = s.taxis.gains;
  o.gains = optim::GainSchedule{g.a, g.A, g.alpha, g.h, g.gamma};
  o.calibrate_gains = g.calibrate;
  o.first_step_m = g.first_step_m;
  o.wavelength_m = channel.wavelength_m();
  o.max_step_m = s.taxis.max_step_m;
  o.iterations = s.taxis.iterations;
  o.packets_per_probe = s.taxis.packets_per_probe;
  o.min_packets = s.taxis.min_packets;
  o.average_iterates = s.taxis.average_iterates;
  o.packet_rate_hz = s.measurement.packet_rate_hz;
  o.speed_mps = s.robot.speed_mps;
  o.time_budget_s = s.taxis.time_budget_s;
  o.stop_window = s.taxis.stop_window;
  o.stop_drift_ratio = s.taxis.stop_drift_ratio;
  o.distance_budget_m = s.taxis.distance_budget_m;
  o.chemotaxis.run_length = s.taxis.chemotaxis.run_length_m;
  o.chemotaxis.hysteresis = s.taxis.chemotaxis.hysteresis_db;
  o.chemotaxis_packets = s.taxis.chemotaxis.packets;
  const ContinuousSpec& c = s.taxis.continuous;
  o.continuous.speed_mps = s.robot.speed_mps;
  o.continuous.window_m = c.window_m;
  o.continuous.min_window_m = std::min(c.window_m, 6.0 * channel.wavelength_m());
  o.continuous.weave_amplitude_m = c.weave_amplitude_m;
  o.continuous.weave_period_m = c.weave_period_m;
  o.continuous.max_turn_rate_radps = c.max_turn_rate_radps;
  o.continuous.arrival_radius_m = c.arrival_radius_m;
  // The peak check tests for a node's sharp RSSI peak; bridge's optimum is a point on a ridge.
  o.continuous.min_prominence_db = s.objective.kind == ObjectiveSpec::Kind::kSeek ? c.min_prominence_db : 0.0;
  o.continuous.escape_m = c.escape_m;
  o.continuous.prominence_radius_m = c.prominence_radius_m;
  o.continuous.follow_limit_m = c.follow_limit_m;
  o.continuous.fit_peak = s.objective.kind == ObjectiveSpec::Kind::kSeek && c.fit_peak;
  o.continuous.peak_core_radii_m = c.peak_core_radii_m;  // the robot's assumption, not the world's
  o.continuous.tracked_fit = c.tracked_fit;
  o.continuous.fit_tolerance_se = c.fit_tolerance_se;
  o.continuous.decorrelation_m = channel.wavelength_m() / 2.0;
  o.continuous.packet_rate_hz = s.measurement.packet_rate_hz;
  o.continuous.time_budget_s = s.taxis.time_budget_s;
  if (s.taxis.distance_budget_m > 0) o.continuous.max_path_m = s.taxis.distance_budget_m;
  const SearchSpec& q = s.taxis.search;
  o.search.level = q.level;
  o.search.radius_m = q.radius_m > 0 ? q.radius_m : s.success_radius_m;  // the task's radius
  o.search.replan_m = q.replan_m;
  o.search.lookahead_m = q.lookahead_m;
  o.search.hypotheses = q.hypotheses;
  o.search.ring_m = q.ring_m;
  o.search.nats_per_metre = q.nats_per_metre;
  o.search.max_path_m = s.taxis.distance_budget_m > 0 ? s.taxis.distance_budget_m : q.max_path_m;
  o.search.time_budget_s = s.taxis.time_budget_s;
  o.search.belief.grid_m = q.grid_m;
  o.search.belief.bin_m = q.bin_m;
  o.search.belief.correlation_m = q.correlation_m;
  o.search.belief.heights_m = q.heights_m;
  return o;
}

namespace {

// Distance from p to segment a-b and the parameter of the closest point.
double segment_distance(const Vec3& a, const Vec3& b, const Vec3& p, double* t) {
  const Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  *t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + *t * d - p).norm();
}


// The planner's geodesic from robot.start to within success_radius_m of `target`: make_floor's
// where the target is a seek node (the same query, the same answer), else planned now.
std::optional<double> geodesic_from_start(const Scenario& s, const Floor& floor, const Vec2& target) {
  for (const auto& [node, geodesic] : floor.seek_geodesics_m)
    if (node == target) return geodesic;
  return floor.planner.geodesic_to_disc_m(s.robot.start.head<2>(), target, s.success_radius_m);
}

}  // namespace

bool navigates(const Scenario& s) {
  const auto a = s.taxis.algorithm;
  return a == TaxisSpec::Algorithm::kFdsa || a == TaxisSpec::Algorithm::kSpsa || a == TaxisSpec::Algorithm::kRdsa;
}

EpisodeResult run_scenario_episode(const Scenario& s, std::uint64_t master_seed, std::uint64_t index, Trace* trace,
                                   const Floor* shared_floor) {
  std::shared_ptr<const Floor> own;
  if (shared_floor == nullptr) own = make_floor(s), shared_floor = own.get();
  const Floor& floor = *shared_floor;
  const std::uint64_t seed = episode_seed(master_seed, index);
  const auto channel = episode_channel(s, master_seed, index);
  const seek::Objective objective = make_objective(s, channel);
  const seek::EpisodeOptions options = episode_options(s, channel);
  robot::PlatformSpec platform;
  platform.flying = s.robot.platform == RobotSpec::Platform::kFlying;
  platform.speed_mps = s.robot.speed_mps;
  platform.motor_noise = s.robot.motor_noise;
  platform.heading_noise_rad = s.robot.heading_noise_rad;
  platform.hover_jitter_m = s.robot.hover_jitter_m;
  platform.dimensions = s.world.dimensions;
  robot::SimulatedRobot robot(channel, s.measurement, platform, floor.plan, s.robot.start,
                              derive_seed(seed, Stream::kMotor), derive_seed(seed, Stream::kSensor));
  const Vec3 optimum = seek::large_scale_optimum(objective, channel, s.world.bounds_min, s.world.bounds_max,
                                                 s.world.dimensions);
  EpisodeResult r;
  r.index = index;
  r.seed = seed;
  r.success_radius_m = s.success_radius_m;
  r.straight_m = (to_vec3(from_vec3(s.robot.start, s.world.dimensions)) - optimum).norm();
  r.geodesic_m = geodesic_from_start(s, floor, optimum.head<2>()).value_or(std::numeric_limits<double>::infinity());
  if (s.world.dimensions == 3) {
    // The planner works in x-y; the height to climb or descend adds in quadrature (a lower bound).
    const double dz = std::max(0.0, std::abs(optimum.z() - s.robot.start.z()) - s.success_radius_m);
    r.geodesic_m = std::hypot(r.geodesic_m, dz);
  }
  Vec3 previous = robot.truth().position;
  double path_before = 0.0;
  if ((previous - optimum).norm() <= s.success_radius_m) r.reach_path_m = 0.0;
  robot.set_move_observer([&](double time_s, const Vec3& true_position, const Vec3& odometry) {
    if (std::isinf(r.reach_path_m)) {
      double t = 0;
      if (segment_distance(previous, true_position, optimum, &t) <= s.success_radius_m) {
        // first point of the segment within the radius (solve |a + t d - o| = R for the smaller t)
        const Vec3 d = true_position - previous;
        const double a2 = d.squaredNorm(), b = 2 * d.dot(previous - optimum);
        const double c = (previous - optimum).squaredNorm() - s.success_radius_m * s.success_radius_m;
        const double disc = std::max(0.0, b * b - 4 * a2 * c);
        const double t_in = a2 > 0 ? std::clamp((-b - std::sqrt(disc)) / (2 * a2), 0.0, 1.0) : 0.0;
        r.reach_path_m = path_before + t_in * std::sqrt(a2);
      }
    }
    path_before = robot.truth().path_length_m;
    r.wall_crossings += floor.plan.crossings(previous, true_position);
    previous = true_position;
    if (trace) trace->moves.push_back({time_s, true_position, odometry});
  });
  seek::EpisodeObserver observer;
  std::map<std::pair<double, std::uint32_t>, Vec3> antennas;  // (time, node) -> antenna, for the trace
  if (trace) {
    trace->optimum = optimum;
    trace->moves.push_back({0.0, robot.truth().position, Vec3::Zero()});
    observer.on_iterate = [&](int k, const VecN& odometry) {
      trace->iterates.push_back({k, to_vec3(odometry), robot.truth().position});
    };
    robot.set_contact_observer([&](double, const Vec3& where) { trace->contacts.push_back(where); });
    robot.set_packet_observer([&](const robot::RssiReading& reading, const Vec3& antenna) {
      antennas[{reading.time_s, reading.node}] = antenna;
    });
    observer.on_reading = [&](const robot::RssiReading& reading, const VecN& odometry) {
      const auto at = antennas.find({reading.time_s, reading.node});
      const Vec3 antenna = at != antennas.end() ? at->second : robot.true_position_at(reading.time_s);
      if (at != antennas.end()) antennas.erase(antennas.begin(), std::next(at));
      trace->samples.push_back({reading.time_s, reading.node, reading.rssi_dbm, to_vec3(odometry), antenna});
    };
  }
  Rng perturbation(derive_seed(seed, Stream::kPerturbation));
  // Goto-style algorithms navigate on the floor plan (a base with move_base); the others drive
  // with what the base senses itself.
  robot::NavigationOptions navigation_options;
  navigation_options.map_from_odometry = to_vec3(from_vec3(s.robot.start, s.world.dimensions));
  if (s.world.dimensions == 3) {
    // Floor and ceiling inflated as the costmap inflates the side walls (a low hall: its middle).
    const double inflation = s.robot.radius_m + kNavigationMargin_m;
    const double lo = s.world.bounds_min.z() + inflation, hi = s.world.bounds_max.z() - inflation;
    navigation_options.z_min_m = lo <= hi ? lo : 0.5 * (lo + hi);
    navigation_options.z_max_m = lo <= hi ? hi : 0.5 * (lo + hi);
  }
  robot::NavigatingDrive navigation(robot, floor.planner, navigation_options);
  robot::Drive& drive = navigates(s) ? static_cast<robot::Drive&>(navigation) : robot;
  seek::SearchMap search_map;
  search_map.grid = floor.search_grid;
  search_map.walls = floor.search_walls;
  search_map.planner = &floor.planner;
  search_map.map_from_odometry = navigation_options.map_from_odometry;  // its start pose on the map (as amcl's)
  search_map.reference_z_m = 0.0;  // the belief's heights are above the robot's antenna
  if (trace) {
    observer.on_decision = [&](const seek::SearchDecision& d, const locate::Posterior& p) {
      trace->decisions.push_back(d);
      if (trace->keep_belief_frames) trace->belief_frames.push_back(p);
    };
    observer.on_belief = [&](const locate::Posterior& p) { trace->belief = p; };
  }
  const seek::EpisodeSummary summary =
      seek::run_episode(objective, options, drive, robot, perturbation, observer, &search_map);
  const Vec3 final_position = robot.truth().position;
  // The reported estimate, reached from where the robot stands by its local odometry (turned by the
  // heading the base has lost, robot.heading_noise_rad: the way it would drive there).
  const Vec3 local = rotated_xy(to_vec3(summary.estimate - robot.odometry()), robot.truth().heading_error_rad);
  const Vec3 estimate = s.world.clamp(final_position + local);
  if (trace) trace->estimate_true = estimate;
  r.final_error_m = (final_position - optimum).norm();
  r.estimate_error_m = (estimate - optimum).norm();
  r.success = r.final_error_m <= s.success_radius_m;
  r.path_length_m = robot.truth().path_length_m;
  r.packets = summary.packets_used;
  r.time_s = summary.time_s;
  r.iterations = summary.iterations;
  r.holds = summary.holds;
  r.termination = summary.termination;
  r.arrived = summary.arrived;
  r.uncertainty_m = summary.uncertainty_m;
  r.rejected_peaks = summary.rejected_peaks;
  r.noise_sigma_db = summary.noise_sigma_db;
  r.sweep_noise_sigma_db = summary.sweep_noise_sigma_db;
  r.gain_fallback = summary.gain_fallback;
  r.contacts = robot.truth().contacts;
  const Vec3 start = to_vec3(from_vec3(s.robot.start, s.world.dimensions));
  const auto ascent = seek::large_scale_ascent(objective, channel, start, floor.plan, optimum, s.success_radius_m);
  r.ascent_reaches = ascent.reached;
  r.ascent_reach_path_m = ascent.reached ? ascent.path_m : std::numeric_limits<double>::infinity();
  return r;
}

void MonteCarloSummary::add(const EpisodeResult& r) {
  ++runs;
  successes += r.success ? 1 : 0;
  arrivals += r.arrived ? 1 : 0;
  false_arrivals += (r.arrived && r.estimate_error_m > r.success_radius_m) ? 1 : 0;
  estimates_within_half += r.estimate_error_m <= 0.5 * r.success_radius_m ? 1 : 0;
  ascent_reaches += r.ascent_reaches ? 1 : 0;
  final_error_m.add(r.final_error_m);
  estimate_error_m.add(r.estimate_error_m);
  path_length_m.add(r.path_length_m);
  path_ratio.add(r.path_ratio());
  reach_ratio.add(r.reach_ratio());
  noticed_reach_ratio.add(r.noticed_reach_ratio());
  geodesic_m.add(r.geodesic_m);
  contacts.add(static_cast<double>(r.contacts));
  wall_crossings += static_cast<std::uint64_t>(r.wall_crossings);
  ascent_reach_ratio.add(r.ascent_reach_ratio());
  packets.add(static_cast<double>(r.packets));
  time_s.add(r.time_s);
}

MonteCarloSummary run_monte_carlo(const Scenario& scenario, const MonteCarloOptions& o) {
  if (o.threads < 1) throw Error("threads: must be >= 1");
  MonteCarloSummary summary;
  const std::uint64_t n = o.runs;
  const auto threads = static_cast<std::uint64_t>(o.threads);
  const std::uint64_t window = 8 * threads;  // bounded reorder buffer
  const std::shared_ptr<const Floor> floor = make_floor(scenario);
  std::mutex mutex;
  std::condition_variable ready, space;
  std::map<std::uint64_t, EpisodeResult> done;
  std::exception_ptr failure;
  std::uint64_t next = 0, consumed = 0;

  auto worker = [&] {
    for (;;) {
      std::uint64_t i = 0;
      {
        std::unique_lock lock(mutex);
        space.wait(lock, [&] { return failure || next >= n || next < consumed + window; });
        if (failure || next >= n) return;
        i = next++;
      }
      try {
        EpisodeResult r = run_scenario_episode(scenario, o.seed, i, nullptr, floor.get());
        std::lock_guard lock(mutex);
        done.emplace(i, std::move(r));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      ready.notify_all();
    }
  };
  std::vector<std::jthread> pool;
  for (std::uint64_t t = 0; t < threads; ++t) pool.emplace_back(worker);
  try {
  while (consumed < n) {
    EpisodeResult r;
    {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return failure || done.count(consumed); });
      if (failure) break;
      r = std::move(done.at(consumed));
      done.erase(consumed);
      ++consumed;
    }
    space.notify_all();
    summary.add(r);
    if (o.on_result) o.on_result(r);
    if (o.on_progress && (consumed % std::max<std::uint64_t>(1, n / 20) == 0 || consumed == n))
      o.on_progress(consumed, n);
  }
  } catch (...) {  // a consumer callback failed: stop the workers, then report it
    std::lock_guard lock(mutex);
    if (!failure) failure = std::current_exception();
  }
  {
    std::lock_guard lock(mutex);
    if (!failure && consumed < n) failure = std::make_exception_ptr(Error("monte carlo: stopped early"));
  }
  space.notify_all();
  pool.clear();
  if (failure) std::rethrow_exception(failure);
  return summary;
}

}  // namespace rftaxis::experiment
