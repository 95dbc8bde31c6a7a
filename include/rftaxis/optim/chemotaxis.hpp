#pragma once
// Baseline: bacterial run-and-tumble chemotaxis (Berg & Brown, "Chemotaxis in Escherichia coli
// analysed by three-dimensional tracking", Nature 239, 1972; Berg, "E. coli in Motion", 2004).
// The robot keeps its heading while the measured value improves and tumbles (draws a new heading
// uniformly on the circle/sphere) when it worsens. No gradient, one sample per move.
#include "rftaxis/core/rng.hpp"
#include "rftaxis/optim/sense.hpp"

#include <Eigen/Core>

#include <optional>

namespace rftaxis::optim {

struct ChemotaxisOptions {
  int dimension = 2;               ///< p: dimension of the space moved in (>= 1)
  double run_length = 0.5;         ///< length of every move [x-unit] (> 0); Berg's "run"
  /// Tumble only when the value worsened by more than this since the previous sample
  /// [value-unit] (>= 0). 0: any worsening tumbles. A threshold of ~1-2 sigma keeps noise
  /// from triggering most tumbles, at the price of runs that overshoot.
  double hysteresis = 0.0;
  Sense sense = Sense::kMaximize;  ///< climb (RSSI) or descend
  void validate() const;           ///< throws rftaxis::Error
};

/// Ask/tell run-and-tumble. Call next_move(y) with the value measured at the current position;
/// it returns the displacement to move next (length run_length).
///   first call                       -> random heading
///   y worse than previous by > hyst. -> tumble: new uniform heading
///   otherwise                        -> keep heading
///   y not finite                     -> tumble, and the previous value is kept as reference
class Chemotaxis {
 public:
  explicit Chemotaxis(ChemotaxisOptions options);

  Eigen::VectorXd next_move(double value, Rng& rng);
  /// The run was stopped by contact with surface normal `normal` (unit, toward the robot): tumble
  /// to a heading uniform over the half circle/sphere facing away from it (heading . normal > 0).
  /// The next next_move keeps it unless the value then worsened.
  void bump(const Eigen::VectorXd& normal, Rng& rng);

  const Eigen::VectorXd& heading() const { return heading_; }  ///< unit vector (empty at start)
  int moves() const { return moves_; }
  int tumbles() const { return tumbles_; }  ///< first heading not counted
  const ChemotaxisOptions& options() const { return options_; }

 private:
  ChemotaxisOptions options_;
  Eigen::VectorXd heading_;
  std::optional<double> previous_;
  int moves_ = 0;
  int tumbles_ = 0;
};

}  // namespace rftaxis::optim
