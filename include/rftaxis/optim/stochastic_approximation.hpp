#pragma once
// The stochastic-approximation loop, ask/tell: propose() gives the probe moves of iteration k,
// update() consumes what was measured and commands the step
//   x_{k+1} = x_k + a_k g_hat(x_k)   (maximise)   or   x_k - a_k g_hat(x_k)   (minimise)
// (Robbins & Monro 1951; Kiefer & Wolfowitz 1952; in Blum & Hafner's taxis, x is the robot's
// position and y the RSSI). Positions are in the SA frame: x_0 plus the commanded steps.
#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/estimator.hpp"
#include "rftaxis/optim/gains.hpp"
#include "rftaxis/optim/probe.hpp"
#include "rftaxis/optim/sense.hpp"

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rftaxis::optim {

enum class Termination {
  kRunning,         ///< neither limit reached yet
  kIterationLimit,  ///< k reached Options::iterations
  kTooManyHolds,    ///< Options::max_consecutive_holds holds in a row
  kStalled,         ///< the iterates stopped drifting (Options::stop_window, stop_drift_ratio)
};
std::string_view to_string(Termination t);

/// StochasticApproximation::Options (namespace scope so it can be a default argument).
struct SaOptions {
  GainSchedule gains;                 ///< a, A, alpha, h, gamma (see GainSchedule)
  Sense sense = Sense::kMaximize;     ///< RSSI is maximised
  /// Largest commanded step |x_{k+1} - x_k| [x-unit]; longer steps are scaled down to it
  /// (a projection onto a ball: the direction is kept). Default: no clipping.
  double max_step = std::numeric_limits<double>::infinity();
  /// An estimate from fewer packets than this is refused (the iteration holds). Default 2.
  int min_packets = 2;
  /// Also keep the Polyak-Ruppert average (x_1 + ... + x_k) / k (Polyak & Juditsky 1992).
  bool average_iterates = false;
  /// Iteration budget n (accepted steps). Default 100.
  int iterations = 100;
  /// Stop after this many holds in a row (a silent node). Default 50.
  int max_consecutive_holds = 50;
  /// The stopping rule a robot can apply to its own iterates (0 = off): after m = stop_window
  /// accepted steps, stop when the net displacement |x_k - x_{k-m}| is below stop_drift_ratio
  /// times the path of those m steps. A climb moves straight (ratio ~1); once the gradient
  /// estimates are noise the steps point anywhere and the ratio falls to that of a random walk,
  /// E|S_m| / (m l) = sqrt(pi / m) / 2 in 2D (0.28 for m = 10), and a walk of m isotropic steps of
  /// equal length exceeds 0.5 m l with probability exp(-(0.5 m)^2 / m) = 0.08 for m = 10.
  int stop_window = 0;
  double stop_drift_ratio = 0.5;
  /// Throws rftaxis::Error naming the field and the value.
  void validate() const;
};

/// What update() did.
struct Step {
  int k = 0;                     ///< the iteration this step belongs to (before advancing)
  Eigen::VectorXd displacement;  ///< commanded move x_{k+1} - x_k; zero when held; always finite
  bool held = false;             ///< no move, k not advanced
  bool clipped = false;          ///< |a_k g| exceeded max_step and was scaled down
  std::string_view hold_reason;  ///< why it held (a string literal); empty otherwise
  double a_k = 0.0;
  double h_k = 0.0;
  GradientEstimate estimate;
};

/// Counts of a run (Ceres-style summary).
struct Summary {
  int iterations = 0;       ///< accepted steps (= k)
  int holds = 0;            ///< updates that did not move
  int clipped_steps = 0;
  long packets_used = 0;    ///< observations consumed, held iterations included
  double step_distance = 0; ///< sum of |displacement| [x-unit]; probe moves not included
  Termination termination = Termination::kRunning;
  std::string brief_report() const;
  std::string full_report() const;
};

class StochasticApproximation {
 public:
  using Options = SaOptions;

  /// x0: the start, whose size is the dimension p. Validates the options (throws rftaxis::Error).
  StochasticApproximation(Estimator estimator, Options options, Eigen::VectorXd x0);

  /// The probe plan of iteration k, made with h_k. A second propose() before update() replaces
  /// the pending plan (e.g. after an aborted probe).
  ProbePlan propose(Rng& rng);
  /// Consumes the observations of the pending plan. Holds (no move, k unchanged) when the
  /// estimate is invalid, has fewer than min_packets packets, or is not finite.
  /// Throws rftaxis::Error if there is no pending plan (a programming error).
  Step update(std::span<const Observation> observations);

  int k() const { return k_; }
  const Eigen::VectorXd& iterate() const { return x_; }  ///< believed x_k in the SA frame
  /// Polyak-Ruppert average of x_1..x_k (x_0 while k = 0); x_k when averaging is off.
  Eigen::VectorXd average() const;
  bool done() const { return termination() != Termination::kRunning; }
  Termination termination() const;
  Summary summary() const;
  const Options& options() const { return options_; }
  const Estimator& estimator() const { return estimator_; }

 private:
  Step hold(Step step, std::string_view reason);

  Estimator estimator_;
  Options options_;
  Eigen::VectorXd x_;
  Eigen::VectorXd sum_x_;
  std::optional<ProbePlan> pending_;
  int k_ = 0;
  int consecutive_holds_ = 0;
  std::vector<Eigen::VectorXd> recent_x_;  ///< x_{k-m}..x_k (stop rule; a ring of m + 1)
  std::vector<double> recent_step_;        ///< |x_{j+1} - x_j| of the last m steps (ring)
  bool stalled_ = false;
  Summary summary_;
};

}  // namespace rftaxis::optim
