#pragma once
// What the robot assumes of the radio before it hears a packet: Gaussian priors on the parameters of
// the law the belief fits (docs/models.md, "The node's belief"),
//   RSSI = P0 - 10 n log10(d / d0) - L_w W + 10 q log10(d_h / d) + e,
// and a scaled-inverse-chi-square prior on the residual variance sigma^2 (Normal-Inverse-Gamma:
// theta | sigma^2 ~ N(m0, sigma^2 V0), V0 = Sigma0 / s0^2, so at sigma = s0 the prior covariance is
// Sigma0 = diag(sd^2)). Nothing here is read from a world: these are textbook ranges, stated and
// justified in docs/ARCHITECTURE.md ("What the robot knows").
#include "rftaxis/core/vec.hpp"

namespace rftaxis::locate {

struct GaussianPrior {
  double mean = 0.0;
  double sd = 1.0;  ///< > 0
};

struct RadioPrior {
  /// P0: the power d0 = 1 m from the node [dBm]. A 2.4 GHz node of -20..+20 dBm loses 40 dB in its
  /// first metre (Friis): P0 in about -60..-20 dBm.
  GaussianPrior p0_dbm{-40.0, 15.0};
  /// n: indoor exponents are 1.6-3.5 on one floor (Rappaport, Table 4.2; Seidel & Rappaport 1992).
  GaussianPrior exponent{2.5, 1.0};
  /// L_w: the loss of one wall [dB] (COST 231 multi-wall: light 3.4, heavy 6.9 dB; glass and doors less).
  GaussianPrior wall_loss_db{5.0, 3.0};
  /// q of the node antenna's cos^q elevation pattern (radio/antenna.hpp): 0 isotropic, 2-3 a dipole.
  GaussianPrior pattern_exponent{1.0, 2.0};
  /// s0: the residual's typical standard deviation [dB]: indoor shadowing 4-8 dB with 3-4 dB of
  /// small-scale fading and noise on one reading (docs/calibrate.md measured 4-8 dB on a real flat).
  double noise_sd_db = 6.0;
  /// nu0 > 0: the prior's weight on sigma^2 in pseudo-observations (small: the data decide).
  double noise_dof = 4.0;

  /// Prior mean of (P0, n, L_w, q).
  Eigen::Vector4d mean() const { return {p0_dbm.mean, exponent.mean, wall_loss_db.mean, pattern_exponent.mean}; }
  /// Prior standard deviations of (P0, n, L_w, q).
  Eigen::Vector4d sd() const { return {p0_dbm.sd, exponent.sd, wall_loss_db.sd, pattern_exponent.sd}; }
  /// Throws ConfigError("locate.prior.KEY") for a non-finite mean or an sd <= 0.
  void validate() const;
};

}  // namespace rftaxis::locate
