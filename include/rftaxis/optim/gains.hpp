#pragma once
// Gain sequences of stochastic approximation and Spall's practical recipe for choosing them.
// Symbols follow Spall (1992, 1998); Blum & Hafner write c_k for our h_k.
#include "rftaxis/optim/probe.hpp"

#include <span>

namespace rftaxis::optim {

/// Power-law gains (Spall 1998, eq. (2)-(3)):
///   a_k = a / (k + 1 + A)^alpha      step gain (the "a_k" of Robbins & Monro 1951)
///   h_k = h / (k + 1)^gamma          probe half-length (Kiefer & Wolfowitz's c_k; Spall's c)
/// for k = 0, 1, 2, ... Which (alpha, gamma) converge, and how fast: check_convergence().
/// Defaults: a = 1, A = 0, h = 1 are placeholders (use calibrate_gains());
/// alpha = 0.602, gamma = 0.101 are Spall's (1998) practical values.
struct GainSchedule {
  double a = 1.0;        ///< a > 0: step-gain scale [x-unit^2 / value-unit for a gradient step]
  double A = 0.0;        ///< A >= 0: stability constant; damps the first steps, not the tail
  double alpha = 0.602;  ///< alpha > 0: step-gain decay exponent
  double h = 1.0;        ///< h > 0: initial probe half-length [x-unit]
  double gamma = 0.101;  ///< gamma >= 0: probe decay exponent (0 = constant probes)

  double a_k(int k) const;
  double h_k(int k) const;
  /// Throws rftaxis::Error naming the symbol and the value, e.g. "optim.gains.a: must be > 0, got -1".
  void validate() const;
};

/// Inputs to Spall's (1998, sec. III) semi-automatic gain selection.
struct GainCalibration {
  int iterations = 0;             ///< n: the iteration budget (> 0); A = 0.1 n
  double noise_sigma = 0.0;       ///< sigma: standard deviation of one measurement (>= 0)
  double gradient_magnitude = 0;  ///< |g0|: gradient norm at x_0, e.g. from gradient_magnitude()
  double first_step = 0.0;        ///< desired |x_1 - x_0| [x-unit] (> 0)
  double min_probe = 0.0;         ///< bounds on h [x-unit]: 0 < min_probe <= max_probe
  double max_probe = 0.0;
  int packets_per_point = 1;      ///< n_p: packets averaged per probe point (>= 1)
  /// The probe difference 2 h |g0| is made `snr` standard deviations of the measured difference
  /// ybar+ - ybar- (whose sd is sigma sqrt(2 / n_p)).
  double snr = 3.0;
  double alpha = 0.602;
  double gamma = 0.101;
  void validate() const;
};

/// Spall's recipe, for a robot:
///   A = 0.1 n;
///   h = clamp(snr sigma sqrt(2/n_p) / (2 |g0|), min_probe, max_probe);
///   a = first_step (A + 1)^alpha / |g0|, so that the first step a_0 |g0| = first_step.
/// Spall states the last rule per component (desired change of each theta_i); a robot has one
/// length scale, so we use norms. Throws rftaxis::Error on invalid inputs.
GainSchedule calibrate_gains(const GainCalibration& c);

/// The noise a sweep sees: the pooled standard deviation of the observations about a straight
/// line fitted along each sweep leg of `plan` (residual sum of squares over m_l - 2 degrees of
/// freedom, summed over the legs with at least 3 observations). On a robot this is the receiver
/// noise plus whatever else varies along the path at scales shorter than the sweep (frozen
/// multipath fading, which standing still never shows). NaN when no leg has 3 observations.
double sweep_noise_sigma(const ProbePlan& plan, std::span<const Observation> observations);

/// |g0| as Spall suggests: the norm of the mean of several gradient estimates taken at x_0
/// (averaging shrinks the perturbation and noise inflation of a single SPSA estimate, whose
/// norm is ~sqrt(p) times too big). Invalid estimates are skipped; throws rftaxis::Error when
/// none is valid or the mean is zero.
double gradient_magnitude(std::span<const GradientEstimate> estimates);

}  // namespace rftaxis::optim
