#pragma once
// What the Wi-Fi driver reports for one packet (docs/models.md, "Measurement"):
//   r = P_rx(x) + eps,  eps ~ N(0, noise_sigma_db^2) i.i.d. per packet;
//   the packet is lost if r < sensitivity_dbm, or at random with probability packet_loss;
//   otherwise the driver reports r rounded to the nearest multiple of quantization_db (1 dBm on
//   real cards; 0 = no rounding). Packets arrive at packet_rate_hz.
// The paper's abstract model f_mes = f + eps is the special case quantization_db = 0, no fading,
// no shadowing (and noise_sigma_db = 0 makes it exact).
#include <cstdint>
#include <optional>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/vec.hpp"

namespace rftaxis::radio {

struct MeasurementSpec {
  double noise_sigma_db = 2.0;     ///< Per-packet Gaussian noise sigma [dB].
  double quantization_db = 1.0;    ///< Reporting step [dB]; 0 = exact.
  double sensitivity_dbm = -95.0;  ///< Below this the packet is not decoded.
  double packet_rate_hz = 30.0;    ///< Packets per second from each node.
  double packet_loss = 0.0;        ///< Random loss probability in [0, 1).
  void validate() const;
};

/// One packet: when and where it was heard, from which node, and the reading (none if lost).
struct RssiSample {
  double time_s = 0.0;
  Vec3 position = Vec3::Zero();  ///< True antenna position (the simulator knows it; a robot does not).
  std::uint32_t node = 0;
  std::optional<double> rssi_dbm;
  bool received() const { return rssi_dbm.has_value(); }
};

/// The receiver's reporting chain; immutable, noise drawn from the caller's Rng.
class Receiver {
 public:
  Receiver() = default;
  explicit Receiver(const MeasurementSpec& spec);
  /// Reading for a packet whose true received power is true_dbm; nullopt if it was lost.
  /// Always draws the same number of variates (3), so streams stay aligned.
  std::optional<double> read_dbm(double true_dbm, Rng& rng) const;
  /// The random part of one packet's reception: the noise it gets and whether it is lost, drawn as
  /// read_dbm draws them. read_dbm(p, rng) is reading(p, draw(rng)): a simulator may skip the
  /// field of a packet that is lost anyway (its true power is never observed).
  struct PacketDraw {
    double noise_db = 0.0;
    bool dropped = false;
  };
  PacketDraw draw(Rng& rng) const;
  /// The reading of a packet of true power true_dbm given its draw; nullopt if it was lost.
  std::optional<double> reading(double true_dbm, const PacketDraw& d) const;
  double packet_interval_s() const { return 1.0 / spec_.packet_rate_hz; }
  const MeasurementSpec& spec() const { return spec_; }

 private:
  MeasurementSpec spec_;
};

/// Round to the nearest multiple of step_db (ties away from zero); step 0 returns value.
double quantize_db(double value_db, double step_db);

}  // namespace rftaxis::radio
