#include "rftaxis/seek/episode.hpp"

#include <cmath>
#include <limits>

#include "rftaxis/core/error.hpp"
#include "rftaxis/optim/stochastic_approximation.hpp"

namespace rftaxis::seek {

void EpisodeOptions::validate() const {
  gains.validate();
  if (!(max_step_m > 0.0)) throw Error("taxis.max_step_m: must be > 0");
  if (iterations < 1) throw Error("taxis.iterations: must be >= 1");
  if (packets_per_probe < 1) throw Error("taxis.packets_per_probe: must be >= 1");
  if (!(packet_rate_hz > 0.0)) throw Error("radio.packet_rate_hz: must be > 0");
  if (!(speed_mps > 0.0)) throw Error("robot.speed_mps: must be > 0");
  if (noise_packets < 2) throw Error("EpisodeOptions::noise_packets: must be >= 2");
  if (!(min_noise_sigma_db > 0.0)) throw Error("EpisodeOptions::min_noise_sigma_db: must be > 0");
  chemotaxis.validate();
}

namespace {

// Runs the robot through the legs of one plan; returns the observations.
class LegRunner {
 public:
  LegRunner(const Objective& objective, const EpisodeOptions& o, robot::Drive& drive, robot::RssiSource& source,
            const EpisodeObserver& observer)
      : objective_(objective), options_(o), drive_(drive), source_(source), observer_(observer) {}

  /// Moves to iterate + offset (odometry frame), discarding what is heard on the way.
  robot::MoveResult go_to(const VecN& target_odometry) {
    const robot::MoveResult m = drive_.move_by(target_odometry - drive_.odometry());
    drain();
    return m;
  }

  /// Collects the objective's observations of one leg relative to `iterate`; returns what its
  /// sweep did (a stand: not blocked).
  robot::MoveResult run_leg(const optim::ProbeLeg& leg, int index, const VecN& iterate,
                            std::vector<optim::Observation>& out) {
    const VecN from = iterate + leg.from.head(iterate.size());
    go_to(from);
    robot::MoveResult swept{VecN::Zero(iterate.size()), false, VecN::Zero(iterate.size())};
    if (leg.sweep) {
      swept = drive_.move_by(leg.to.head(iterate.size()) - leg.from.head(iterate.size()));
    } else {
      // n packets from each node involved arrive in about n / rate (+ one period of phase).
      drive_.hold((leg.packets + 0.5) / options_.packet_rate_hz);
    }
    readings_.clear();
    source_.poll(drive_.now_s(), readings_);
    for (const auto& r : readings_)
      if (observer_.on_reading) observer_.on_reading(r, drive_.odometry_at(r.time_s));
    const double gap = 1.0 / options_.packet_rate_hz;
    append_observations(objective_, readings_, index, gap,
                        [&](double t) { return Eigen::VectorXd(drive_.odometry_at(t) - iterate); }, out);
    return swept;
  }

  /// Stands at `where` until `packets` observations of the objective are heard (or 4x their
  /// time has passed); returns their sample standard deviation (0 with fewer than 2). Standing
  /// still the fading is frozen: this is the receiver's noise, not the spatial scatter.
  double standing_noise_sd(int packets, const VecN& where) {
    std::vector<optim::Observation> heard;
    const optim::ProbeLeg stand{Eigen::VectorXd::Zero(where.size()), Eigen::VectorXd::Zero(where.size()), false,
                                packets};
    for (int tries = 0; tries < 4 && static_cast<int>(heard.size()) < packets; ++tries) run_leg(stand, 0, where, heard);
    if (heard.size() < 2) return 0.0;
    double mean = 0.0, ss = 0.0;
    for (const auto& h : heard) mean += h.value;
    mean /= static_cast<double>(heard.size());
    for (const auto& h : heard) ss += (h.value - mean) * (h.value - mean);
    return std::sqrt(ss / static_cast<double>(heard.size() - 1));
  }

  void drain() {
    readings_.clear();
    source_.poll(drive_.now_s(), readings_);
    for (const auto& r : readings_)
      if (observer_.on_reading) observer_.on_reading(r, drive_.odometry_at(r.time_s));
  }

 private:
  const Objective& objective_;
  const EpisodeOptions& options_;
  robot::Drive& drive_;
  robot::RssiSource& source_;
  const EpisodeObserver& observer_;
  std::vector<robot::RssiReading> readings_;
};

bool over_budget(const EpisodeOptions& o, const robot::Drive& drive, double odometry_distance) {
  return (o.time_budget_s > 0 && drive.now_s() >= o.time_budget_s) ||
         (o.distance_budget_m > 0 && odometry_distance >= o.distance_budget_m);
}

optim::Estimator make_estimator(const EpisodeOptions& o, double sweep_packets) {
  switch (o.algorithm) {
    case Algorithm::kSpsa: return optim::Spsa{o.packets_per_probe};
    case Algorithm::kRdsa: return optim::Rdsa{o.packets_per_probe};
    default:
      if (o.linear_fit) return optim::LinearFit{std::max(3, static_cast<int>(sweep_packets))};
      return optim::CentralDifference{o.packets_per_probe};
  }
}

// The SA loop's options from the episode's (gains: the scenario's, until calibrated).
optim::SaOptions sa_options_for(const Objective& objective, const EpisodeOptions& o) {
  optim::SaOptions sa_options;
  sa_options.gains = o.gains;
  sa_options.sense = sense(objective);
  sa_options.max_step = o.max_step_m;
  sa_options.min_packets = o.min_packets;
  sa_options.average_iterates = o.average_iterates;
  sa_options.iterations = o.iterations;
  sa_options.max_consecutive_holds = o.max_consecutive_holds;
  sa_options.stop_window = o.stop_window;
  sa_options.stop_drift_ratio = o.stop_drift_ratio;
  return sa_options;
}

// The noise the robot measured for its calibration (docs/optim.md, "Where sigma comes from").
struct MeasuredNoise {
  double standing_db = std::numeric_limits<double>::quiet_NaN();  ///< s.d. standing (floored)
  double sweep_db = std::numeric_limits<double>::quiet_NaN();     ///< scatter along the g0 sweeps
  bool gradient_fallback = false;  ///< |g0| not estimable: 1 dB/m assumed (EpisodeSummary::gain_fallback)
};

// Gains from the robot's own measurements at `start`, which it returns to: the sample s.d. of the
// objective over packets heard standing still (floored at min_noise_sigma_db), and the scatter
// about the trend along its calibration sweeps, which also sees the frozen fading a standing
// robot cannot; it calibrates on the larger.
optim::GainSchedule calibrated_gains(LegRunner& legs, const optim::Estimator& estimator, const EpisodeOptions& o, int p,
                                     const VecN& start, Rng& rng, MeasuredNoise& noise) {
  noise.standing_db = std::max(legs.standing_noise_sd(o.noise_packets, start), o.min_noise_sigma_db);
  double sweep_ss = 0.0;
  int sweeps = 0;
  // Spall (1998): |g0| from a few estimates at x0 with the provisional h, then the recipe.
  std::vector<optim::Observation> obs;
  std::vector<optim::GradientEstimate> g0;
  for (int i = 0; i < 2; ++i) {
    const optim::ProbePlan plan = optim::plan(estimator, p, o.gains.h, rng);
    obs.clear();
    for (std::size_t l = 0; l < plan.legs.size(); ++l) legs.run_leg(plan.legs[l], static_cast<int>(l), start, obs);
    g0.push_back(optim::estimate(estimator, plan, obs));
    const double s = optim::sweep_noise_sigma(plan, obs);
    if (std::isfinite(s)) sweep_ss += s * s, ++sweeps;
  }
  if (sweeps > 0) noise.sweep_db = std::sqrt(sweep_ss / sweeps);
  legs.go_to(start);
  optim::GainCalibration c;
  c.iterations = o.iterations;
  c.noise_sigma = std::isfinite(noise.sweep_db) ? std::max(noise.standing_db, noise.sweep_db) : noise.standing_db;
  try {
    c.gradient_magnitude = optim::gradient_magnitude(g0);
  } catch (const Error&) {
    c.gradient_magnitude = 1.0;  // silent start: fall back to 1 dB/m, and say so in the record
    noise.gradient_fallback = true;
  }
  c.first_step = o.first_step_m;
  c.min_probe = o.linear_fit ? 3.0 * o.wavelength_m : 0.1;  // a sweep of 2h spans > lambda
  c.max_probe = 2.0;
  c.packets_per_point = o.packets_per_probe;
  c.alpha = o.gains.alpha;
  c.gamma = o.gains.gamma;
  return optim::calibrate_gains(c);
}

// The odometry path length, summed move by move (for the distance budget).
struct Odometer {
  explicit Odometer(const robot::Drive& d) : drive(d), last(d.odometry()) {}
  void track() {
    distance_m += (drive.odometry() - last).norm();
    last = drive.odometry();
  }
  const robot::Drive& drive;
  VecN last;
  double distance_m = 0.0;
};

EpisodeSummary run_sa(const Objective& objective, const EpisodeOptions& o, robot::Drive& drive,
                      robot::RssiSource& source, Rng& rng, const EpisodeObserver& observer) {
  LegRunner legs(objective, o, drive, source, observer);
  const int p = drive.dimensions();
  const VecN start = drive.odometry();
  optim::SaOptions sa_options = sa_options_for(objective, o);
  // A sweep of length 2h at speed v hears about 2h v^-1 rate packets; the plan's hint only.
  const double sweep_packets = 2 * o.gains.h * o.packet_rate_hz / o.speed_mps;
  optim::Estimator estimator = make_estimator(o, sweep_packets);
  MeasuredNoise noise;
  if (o.calibrate_gains) sa_options.gains = calibrated_gains(legs, estimator, o, p, start, rng, noise);

  optim::StochasticApproximation sa(estimator, sa_options, Eigen::VectorXd(start));
  Odometer odometer(drive);
  if (observer.on_iterate) observer.on_iterate(0, start);
  // x_k is where the robot really is at the start of iteration k, in its odometry frame: usually
  // the SA iterate, but a move stopped by the world's bounds leaves it short, and probing around a
  // point the robot could not reach would be meaningless.
  VecN x = start;
  VecN sum_x = VecN::Zero(p);
  int averaged = 0;
  std::vector<optim::Observation> obs;
  while (!sa.done() && !over_budget(o, drive, odometer.distance_m)) {
    const optim::ProbePlan plan = sa.propose(rng);
    obs.clear();
    for (std::size_t l = 0; l < plan.legs.size(); ++l) {
      legs.run_leg(plan.legs[l], static_cast<int>(l), x, obs);
      odometer.track();
    }
    const optim::Step step = sa.update(obs);
    legs.go_to(x + step.displacement);
    odometer.track();
    x = drive.odometry();
    if (!step.held) {
      sum_x += x;
      ++averaged;
      if (observer.on_iterate) observer.on_iterate(sa.k(), x);
    }
  }
  const optim::Summary summary = sa.summary();
  EpisodeSummary out;
  out.iterations = summary.iterations;
  out.holds = summary.holds;
  out.packets_used = summary.packets_used;
  out.time_s = drive.now_s();
  // Polyak-Ruppert average of the positions reached (x_1..x_k), or the last one.
  out.estimate = o.average_iterates && averaged > 0 ? VecN(sum_x / averaged) : x;
  out.termination = sa.done() ? std::string(optim::to_string(sa.termination())) : "budget";
  out.gains_used = sa_options.gains;
  out.arrived = sa.termination() == optim::Termination::kStalled;
  out.noise_sigma_db = noise.standing_db;
  out.sweep_noise_sigma_db = noise.sweep_db;
  out.gain_fallback = noise.gradient_fallback;
  return out;
}

EpisodeSummary run_chemotaxis(const Objective& objective, const EpisodeOptions& o, robot::Drive& drive,
                              robot::RssiSource& source, Rng& rng, const EpisodeObserver& observer) {
  LegRunner legs(objective, o, drive, source, observer);
  optim::ChemotaxisOptions copt = o.chemotaxis;
  copt.dimension = drive.dimensions();
  copt.sense = sense(objective);
  optim::Chemotaxis chemo(copt);
  // Same number of moves as FDSA's probe legs (2p per iteration).
  const int moves = o.iterations * 2 * drive.dimensions();
  std::vector<optim::Observation> obs;
  EpisodeSummary out;
  double distance = 0.0;
  // First reading where it stands.
  optim::ProbeLeg stand{Eigen::VectorXd::Zero(drive.dimensions()), Eigen::VectorXd::Zero(drive.dimensions()), false,
                        o.chemotaxis_packets};
  legs.run_leg(stand, 0, drive.odometry(), obs);
  for (int m = 0; m < moves && !over_budget(o, drive, distance); ++m) {
    double value = std::numeric_limits<double>::quiet_NaN();
    if (!obs.empty()) {
      double sum = 0;
      for (const auto& ob : obs) sum += ob.value;
      value = sum / static_cast<double>(obs.size());
    }
    out.packets_used += static_cast<long>(obs.size());
    const Eigen::VectorXd move = chemo.next_move(value, rng);
    obs.clear();
    // Measure while running; top up standing if the run heard too few packets.
    optim::ProbeLeg run{Eigen::VectorXd::Zero(move.size()), move, true, o.chemotaxis_packets};
    const robot::MoveResult ran = legs.run_leg(run, 0, drive.odometry(), obs);
    if (ran.blocked) {  // tumbles on contact, away from what it touched
      chemo.bump(Eigen::VectorXd(ran.contact_normal), rng);
      ++out.contacts;
    }
    if (static_cast<int>(obs.size()) < o.chemotaxis_packets) legs.run_leg(stand, 0, drive.odometry(), obs);
    distance += ran.displacement_m.norm();
    if (observer.on_iterate) observer.on_iterate(m + 1, drive.odometry());
    out.iterations = m + 1;
  }
  out.time_s = drive.now_s();
  out.estimate = drive.odometry();
  out.termination = out.iterations == moves ? "move limit" : "budget";
  return out;
}

}  // namespace

EpisodeSummary run_episode(const Objective& objective, const EpisodeOptions& options, robot::Drive& drive,
                           robot::RssiSource& source, Rng& perturbation_rng, const EpisodeObserver& observer,
                           const SearchMap* search_map) {
  options.validate();
  if (options.algorithm == Algorithm::kSearch) {
    const auto* seek = std::get_if<SeekObjective>(&objective);
    if (seek == nullptr) throw Error("taxis.algorithm: search seeks one node (a bridge objective is not supported yet)");
    if (search_map == nullptr) throw Error("run_episode: search needs the robot's floor (SearchMap)");
    SearchObserver search_observer;
    search_observer.on_position = [&](const VecN& x) {
      if (observer.on_iterate) observer.on_iterate(0, x);
    };
    search_observer.on_reading = observer.on_reading;
    search_observer.on_decision = observer.on_decision;
    const SearchResult r = run_search(*seek, options.search, *search_map, drive, source, perturbation_rng, search_observer);
    if (observer.on_belief) observer.on_belief(r.posterior);
    EpisodeSummary out;
    out.iterations = r.decisions;
    out.packets_used = r.packets_used;
    out.time_s = r.time_s;
    out.estimate = r.estimate;
    out.termination = r.termination;
    out.arrived = r.arrived;
    out.uncertainty_m = r.region90_radius_m;
    out.contacts = r.contacts;
    out.p_within = r.p_within;
    return out;
  }
  if (options.algorithm == Algorithm::kContinuous) {
    const auto r = run_continuous(objective, options.continuous, drive, source, perturbation_rng,
                                  [&](const VecN& x) {
                                    if (observer.on_iterate) observer.on_iterate(0, x);
                                  },
                                  observer.on_reading);
    EpisodeSummary out;
    out.iterations = r.passes;
    out.packets_used = r.packets_used;
    out.time_s = r.time_s;
    out.estimate = r.estimate;
    out.termination = r.arrived ? "arrived" : "budget";
    out.arrived = r.arrived;
    out.uncertainty_m = r.uncertainty_m;
    out.rejected_peaks = r.rejected_peaks;
    out.contacts = r.contacts;
    return out;
  }
  if (options.algorithm == Algorithm::kChemotaxis)
    return run_chemotaxis(objective, options, drive, source, perturbation_rng, observer);
  return run_sa(objective, options, drive, source, perturbation_rng, observer);
}

}  // namespace rftaxis::seek
