#pragma once
// One taxis episode: a robot (through Drive + RssiSource only) runs an algorithm on an objective.
//  - fdsa / spsa / rdsa: the ask/tell StochasticApproximation loop of optim, with the estimator
//    chosen (central differences or linear fit for FDSA; SPSA; RDSA). Probe legs are executed as
//    moves relative to the iterate in the odometry frame; every packet heard on a leg becomes an
//    observation at the odometry position of its arrival.
//  - chemotaxis: run-and-tumble on the objective value averaged over each run.
// The episode knows nothing of the truth; scoring (errors against the optimum, reach) is done by
// the caller through the EpisodeObserver, which sees every move and iterate.
#include <functional>
#include <limits>
#include <string>

#include "rftaxis/optim/chemotaxis.hpp"
#include "rftaxis/optim/estimator.hpp"
#include "rftaxis/optim/gains.hpp"
#include "rftaxis/robot/interfaces.hpp"
#include "rftaxis/seek/continuous.hpp"
#include "rftaxis/seek/objective.hpp"
#include "rftaxis/seek/search.hpp"

namespace rftaxis::seek {

enum class Algorithm { kFdsa, kSpsa, kRdsa, kChemotaxis, kContinuous, kSearch };

struct EpisodeOptions {
  Algorithm algorithm = Algorithm::kFdsa;
  bool linear_fit = false;          ///< FDSA estimator: linear fit over sweeps (else central differences)
  optim::GainSchedule gains;        ///< a, A, alpha, h, gamma
  bool calibrate_gains = false;     ///< Spall's calibration at the start (replaces a, A, h)
  double first_step_m = 1.0;        ///< calibration: desired first step
  /// Calibration: packets the robot listens to, standing still at its start, to estimate the
  /// noise of one measurement of the objective itself (its sample standard deviation).
  int noise_packets = 30;
  /// Calibration: the estimate is never taken below this [dB] (a 1 dB reporting step alone
  /// contributes 1/sqrt(12) = 0.29 dB once the robot moves; 30 packets give sigma within ~13 %).
  double min_noise_sigma_db = 0.5;
  double wavelength_m = 0.125;      ///< calibration: lower bound of h for a sweep (> lambda / 2)
  double max_step_m = 2.0;
  int iterations = 60;
  int packets_per_probe = 5;
  int min_packets = 2;
  bool average_iterates = false;
  double packet_rate_hz = 30.0;     ///< of the node(s): how long to listen for n packets
  double speed_mps = 0.5;           ///< the robot's speed: how many packets a sweep hears
  double time_budget_s = 0.0;       ///< 0 = none
  double distance_budget_m = 0.0;   ///< 0 = none (odometry distance)
  optim::ChemotaxisOptions chemotaxis;
  int chemotaxis_packets = 5;
  int max_consecutive_holds = 50;
  int stop_window = 0;              ///< SA stopping rule on the robot's own iterates (0 = off; SaOptions)
  double stop_drift_ratio = 0.5;
  ContinuousOptions continuous;
  SearchOptions search;
  void validate() const;
};

/// What happened, from the robot's point of view.
struct EpisodeSummary {
  int iterations = 0, holds = 0;
  long packets_used = 0;
  double time_s = 0.0;
  VecN estimate;          ///< reported optimum in the odometry frame (iterate, or its average)
  std::string termination;
  optim::GainSchedule gains_used;
  double noise_sigma_db = std::numeric_limits<double>::quiet_NaN();  ///< calibration: the noise the robot estimated standing at its start (NaN: none)
  /// calibration, sweeps (linear fit): the scatter about the trend along its calibration sweeps,
  /// fading included (optim::sweep_noise_sigma; NaN: no sweep). It calibrates on the larger.
  double sweep_noise_sigma_db = std::numeric_limits<double>::quiet_NaN();
  /// calibration: |g0| could not be estimated at the start (no valid gradient estimate, or a mean
  /// of zero: e.g. no packet heard), so the gains assume |g0| = 1 dB/m.
  bool gain_fallback = false;
  bool arrived = false;       ///< the robot declared it is there (continuous: arrival; SA: stopping rule)
  double uncertainty_m = 0;   ///< continuous: radius of the estimate
  int rejected_peaks = 0;     ///< continuous: peaks its check rejected
  int contacts = 0;           ///< continuous, chemotaxis: moves its bumper stopped (as it counted them)
  /// search: P(node within the search's radius of where the robot ended), by its final belief.
  double p_within = std::numeric_limits<double>::quiet_NaN();
};

/// Hooks for traces and scoring; all optional.
struct EpisodeObserver {
  std::function<void(int k, const VecN& iterate_odometry)> on_iterate;
  std::function<void(const robot::RssiReading&, const VecN& odometry)> on_reading;
  /// search: each decision with the belief it was made on.
  std::function<void(const SearchDecision&, const locate::Posterior&)> on_decision;
  /// search: the final belief.
  std::function<void(const locate::Posterior&)> on_belief;
};

/// `search_map`: what the robot knows of its floor; required by Algorithm::kSearch (throws
/// rftaxis::Error without it), unused otherwise.
EpisodeSummary run_episode(const Objective& objective, const EpisodeOptions& options, robot::Drive& drive,
                           robot::RssiSource& source, Rng& perturbation_rng, const EpisodeObserver& observer = {},
                           const SearchMap* search_map = nullptr);

}  // namespace rftaxis::seek
