#pragma once
// Small-scale multipath fading, deterministic in space: the field at the antenna is a sum of plane
// waves at the carrier wavelength (Clarke 1968; Jakes 1974), frozen per environment realisation:
//   E(x) = sqrt(K/(K+1)) e^{j(phi_0 - k |x - x_tx|)}  +  sum_n a_n e^{j(k u_n . x + phi_n)},
// k = 2 pi / lambda, u_n uniform on the circle (2D) or sphere (3D), phi_n ~ U[0, 2pi),
// |a_n| Rayleigh-drawn then scaled so sum |a_n|^2 = 1/(K+1). The first term is the line of sight,
// a spherical wave from the transmitter (Rician K factor); K = 0 gives Rayleigh fading.
// Gain [dB] = 10 log10 |E|^2, floored at floor_db (a deep null is finite, as a real receiver's).
// Properties (tested): spatial mean power 1 (0 dB); E[E(x) E*(x+d)] = J0(k|d|) in 2D,
// sin(k|d|)/(k|d|) in 3D (first zero 0.383 lambda in 2D, 0.5 lambda in 3D); |E| Rayleigh for K = 0.
// Evaluation: field() sums the waves with fast_sincos (radio/fast_math.hpp, ~1 ulp per term) in a
// loop the compiler vectorises, in four fixed lanes; it agrees with field_reference() (libm sin/cos,
// one running sum) to ~1e-15 relative in |E|^2.
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/vec.hpp"

namespace rftaxis::radio {

struct FadingSpec {
  enum class Model { kNone, kMultipath };
  Model model = Model::kNone;
  int paths = 24;          ///< Number of scattered plane waves N.
  double rician_k = 0.0;   ///< K factor, linear (LOS power / scattered power); 0 = Rayleigh.
  double floor_db = -40.0; ///< Lowest gain reported in a null [dB].
  void validate() const;
};

class MultipathFading {
 public:
  MultipathFading() = default;  ///< No fading: gain_db() = 0 everywhere.
  /// One realisation for a transmitter at tx_position, in `dims` dimensions.
  static MultipathFading realize(const FadingSpec& spec, double wavelength_m, int dims,
                                 const Vec3& tx_position, Rng& rng);

  std::complex<double> field(const Vec3& x) const;  ///< Complex amplitude E(x) (unit mean power).
  double gain_db(const Vec3& x) const;              ///< 10 log10 |E(x)|^2, >= floor_db.
  /// The same sum with std::sin/std::cos and one running sum, in wave order: the reference the
  /// tests and benchmarks compare field() and the line sampler with.
  std::complex<double> field_reference(const Vec3& x) const;
  /// 10 log10 |E|^2 of a power |E|^2, floored at floor_db (what gain_db applies to |field(x)|^2).
  double power_to_gain_db(double power) const;
  bool enabled() const { return enabled_; }
  double wavelength_m() const { return wavelength_m_; }

  // Read-only view of the realisation, for samplers that evaluate it another way.
  std::size_t wave_count() const { return wave_count_; }  ///< N (the arrays are padded to 4).
  /// Wavevectors k u_n [rad/m] and amplitudes a_n e^{j phi_n}, zero-padded to a multiple of 4 waves.
  std::span<const double> kx() const { return kx_; }
  std::span<const double> ky() const { return ky_; }
  std::span<const double> kz() const { return kz_; }
  std::span<const double> amplitude_re() const { return re_; }
  std::span<const double> amplitude_im() const { return im_; }
  double los_amplitude() const { return los_amplitude_; }  ///< sqrt(K/(K+1)).
  double los_phase() const { return los_phase_; }          ///< phi_0 [rad].
  double wavenumber() const { return k_; }                 ///< k = 2 pi / lambda [rad/m].
  const Vec3& tx_position() const { return tx_; }
  double floor_db() const { return floor_db_; }

  /// Number of lanes the wave arrays are padded to (padding waves have k = 0 and a = 0).
  static constexpr std::size_t kLanes = 4;

 private:
  // Structure of arrays: wavevector components and complex amplitudes a_n e^{j phi_n}.
  std::vector<double> kx_, ky_, kz_, re_, im_;
  std::size_t wave_count_ = 0;
  double floor_power_ = 1e-4;  // 10^(floor_db / 10)
  Vec3 tx_ = Vec3::Zero();
  double los_amplitude_ = 0.0, los_phase_ = 0.0, k_ = 0.0, wavelength_m_ = 0.0, floor_db_ = -40.0;
  bool enabled_ = false;
};

}  // namespace rftaxis::radio
