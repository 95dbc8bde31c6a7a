#pragma once
// Correlated log-normal shadowing (Gudmundson 1991): a zero-mean Gaussian field S(x) [dB] with
//   Var S = sigma^2,   corr(S(x), S(x + d)) = exp(-|d| / d_c),
// d_c = correlation_m (the distance at which the correlation falls to 1/e).
// Realised as a sum of M random cosines (random Fourier features, Rahimi & Recht 2007; the
// spectral method of Shinozuka & Deodatis 1991): S(x) = sigma sqrt(2/M) sum_m cos(k_m . x + phi_m),
// phi_m ~ U[0, 2pi), k_m drawn from the spectral density of the exponential covariance, which in
// any dimension is the isotropic multivariate Cauchy law with scale 1/d_c (k = z / (d_c |w|),
// z ~ N(0, I), w ~ N(0, 1)). Then E[cos(k . d)] = exp(-|d|/d_c) exactly: the covariance is the
// Gudmundson one in expectation over realisations, S is evaluable anywhere without a grid, and a
// realisation is a deterministic function of position. For M in the hundreds S is Gaussian to a
// good approximation (central limit theorem).
// Band limit: the exponential model is rough at all scales (a fraction P = 1/sqrt(1 + R^2) of the
// power, in 2D, lies at |k| d_c > R), but shadowing is the *local mean* power, measured by averaging
// over many wavelengths (Lee 1985); below that scale the variation is the multipath's. Components
// with a wavelength 2 pi/|k| shorter than min_scale_m are therefore redrawn (R = 2 pi d_c/min_scale_m)
// and the amplitude keeps Var S = sigma^2. The covariance is then
//   C(d) = sigma^2 (e^{-|d|/d_c} - T(d)) / (1 - P),   T(d) = E[cos(k.d); |k| d_c > R],
// which the tests evaluate by quadrature; min_scale_m = 0 gives Gudmundson's model exactly.
// Evaluation: value_db() uses fast_sincos (radio/fast_math.hpp, ~1 ulp) in a vectorised loop with
// four fixed lanes (~1e-15 dB from value_db_reference()).
#include <cstddef>
#include <span>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/vec.hpp"

namespace rftaxis::radio {

struct ShadowingSpec {
  double sigma_db = 4.0;       ///< Standard deviation [dB]; indoor 3-8 dB typical.
  double correlation_m = 2.0;  ///< Decorrelation distance d_c [m] (correlation 1/e).
  int components = 256;        ///< M, number of cosines.
  double min_scale_m = -1.0;   ///< Shortest spatial wavelength [m]; < 0: d_c / 4; 0: no band limit.
  double effective_min_scale_m() const { return min_scale_m < 0 ? correlation_m / 4.0 : min_scale_m; }
  void validate() const;
};

class CorrelatedShadowing {
 public:
  CorrelatedShadowing() = default;  ///< No shadowing: value_db() = 0 everywhere.
  /// Draws one realisation in `dims` (2: k in the xy plane; 3: in space).
  static CorrelatedShadowing realize(const ShadowingSpec& spec, int dims, Rng& rng);

  double value_db(const Vec3& x) const;
  /// The same sum with std::cos and one running sum (the reference for tests and benchmarks).
  double value_db_reference(const Vec3& x) const;
  /// value_db at every (xs[i], ys[j], z), into out[j * xs.size() + i], by the angle-addition
  /// formula cos(a + b) = cos a cos b - sin a sin b with a = k_x x, b = k_y y + k_z z + phi: one
  /// sine and cosine per component and grid line instead of per point, so a whole grid costs
  /// about what (xs + ys) points do. Equal to value_db up to rounding (a few ulp of the sum);
  /// for searches over a grid, not for the readings.
  void values_on_grid_db(std::span<const double> xs, std::span<const double> ys, double z,
                         std::span<double> out) const;
  /// For central differences of step h along the first `axes` axes: cos and sin of k_{m,i} h for
  /// every component m and axis i (at [i * M + m]).
  struct ProbeSteps {
    double h = 0.0;
    int axes = 0;
    std::vector<double> cos_step, sin_step;
  };
  ProbeSteps probe_steps(double h, int axes) const;
  /// value_db at x +- h e_i for the steps' axes, into out[2 i] (+) and out[2 i + 1] (-), by
  /// angle addition, cos(t +- d) = cos t cos d -+ sin t sin d: one sine and cosine per component
  /// for all of them. Equal to value_db there up to rounding (a few ulp of the sum, as the grid).
  void probes_db(const Vec3& x, const ProbeSteps& steps, std::span<double> out) const;
  double sigma_db() const { return sigma_db_; }

  // Read-only view of the realisation, for samplers that evaluate it another way.
  std::span<const double> kx() const { return kx_; }  ///< k_m [rad/m], M entries.
  std::span<const double> ky() const { return ky_; }
  std::span<const double> kz() const { return kz_; }
  std::span<const double> phase() const { return phase_; }  ///< phi_m [rad].
  double amplitude_db() const { return amplitude_db_; }     ///< sigma sqrt(2/M) [dB].

 private:
  std::vector<double> kx_, ky_, kz_, phase_;
  double amplitude_db_ = 0.0;  // sigma sqrt(2/M)
  double k_max_ = 0.0;         // max_m |k_m| [rad/m]
  double sigma_db_ = 0.0;
};

}  // namespace rftaxis::radio
