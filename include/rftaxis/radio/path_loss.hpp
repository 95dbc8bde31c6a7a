#pragma once
// Large-scale path loss models. Loss in dB (positive = weaker), distance in metres.
// Both models reproduce ns-3 3.37 (src/propagation/model/propagation-loss-model.cc) exactly,
// including their behaviour near the transmitter; see docs/models.md.
#include <concepts>
#include <variant>

namespace rftaxis::radio {

/// Log-distance path loss (Rappaport, "Wireless Communications", eq. 4.68):
///   L(d) = L0 + 10 * gamma * log10(d / d0)     for d > d0,
/// and inside d0 one of two near-field shapes (`near_field`):
///   kFlat (default):  L(d) = L0 for d <= d0 (including d -> 0), as ns-3's LogDistance does. The
///     flat top is a modelling convenience, not physics: the law is only claimed valid beyond d0,
///     and clamping keeps the power finite and continuous at the transmitter.
///   kContinued:  the law goes on below d0 down to min_distance_m, L(d) = L(max(d, d_min)), a
///     sharp peak as a real antenna pair shows it (the power still rises as d^-gamma inside d0;
///     d_min stands in for the antennas' size and height offset, below which no robot gets).
struct LogDistancePathLoss {
  enum class NearField { kFlat, kContinued };
  double exponent = 3.0;              ///< gamma (n): 2 free space, 2.7-3.5 indoor, 4-6 obstructed.
  double reference_distance_m = 1.0;  ///< d0 [m].
  double reference_loss_db = 46.6777; ///< L0 [dB] at d0 (ns-3 default: Friis at 1 m, 5.15 GHz).
  NearField near_field = NearField::kFlat;
  double min_distance_m = 0.1;        ///< d_min [m] of kContinued (0 < d_min <= d0).

  double loss_db(double distance_m) const;
  void validate() const;  ///< Throws rftaxis::Error naming the field if a value is impossible.
};

/// Friis free-space loss (Friis 1946): L(d) = -10 log10(lambda^2 / (16 pi^2 d^2 L_sys)),
/// clamped below at min_loss_db (ns-3's MinLoss) and equal to min_loss_db at d <= 0.
/// Valid in the far field (d >~ 3 lambda); nearer it is extrapolated unchanged (as ns-3).
struct FriisPathLoss {
  double frequency_hz = 2.4e9;  ///< Carrier frequency f [Hz]; lambda = c / f.
  double system_loss = 1.0;     ///< L_sys >= 1, linear (not dB), as ns-3's SystemLoss.
  double min_loss_db = 0.0;     ///< Floor of the loss [dB] (no gain at tiny distances).

  double loss_db(double distance_m) const;
  void validate() const;
};

template <class M>
concept PathLossModel = requires(const M& m, double d) {
  { m.loss_db(d) } -> std::convertible_to<double>;
  m.validate();
};
static_assert(PathLossModel<LogDistancePathLoss> && PathLossModel<FriisPathLoss>);

/// The closed family, chosen once per scenario.
using PathLoss = std::variant<LogDistancePathLoss, FriisPathLoss>;

inline double path_loss_db(const PathLoss& model, double distance_m) {
  return std::visit([distance_m](const auto& m) { return m.loss_db(distance_m); }, model);
}

}  // namespace rftaxis::radio
