#pragma once
// The radio channel of one environment realisation: nodes (transmitters) in a world with walls,
//   P_rx(x) = P_tx - L_path(|x - x_tx|) - L_walls(x_tx, x) + S(x) + F(x)      [dBm]
// with S the node's correlated shadowing and F its small-scale fading (docs/models.md).
// `mean_dbm` is the large-scale field (no F): what an objective's optimum is judged on.
// Immutable after realize(); every const method is thread-safe.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rftaxis/core/vec.hpp"
#include "rftaxis/radio/antenna.hpp"
#include "rftaxis/radio/fading.hpp"
#include "rftaxis/radio/measured_field.hpp"
#include "rftaxis/radio/path_loss.hpp"
#include "rftaxis/radio/shadowing.hpp"
#include "rftaxis/radio/walls.hpp"

namespace rftaxis::radio {

struct Node {
  std::string name;
  Vec3 position = Vec3::Zero();  ///< [m]; z = 0 in a 2D world.
  double tx_power_dbm = 20.0;
  /// 2D world: the antenna's height above the receiver's antenna plane [m] (an anchor on a wall
  /// above a ground robot's tag); the radio sees the node at position + height_m z, the task and
  /// its scoring at `position`. Must be 0 in a 3D world, where position.z() says it.
  double height_m = 0.0;
  ElevationPattern antenna{};  ///< isotropic unless a pattern is given (radio/antenna.hpp)
  /// Where the radio sees the antenna: position + height_m z.
  Vec3 antenna_position() const { return position + Vec3(0.0, 0.0, height_m); }
};

/// Everything needed to draw a channel; plain data, as read from a scenario.
struct ChannelSpec {
  int dimensions = 2;  ///< 2 or 3.
  double frequency_hz = 2.4e9;
  PathLoss path_loss = LogDistancePathLoss{};
  std::vector<Wall> walls;
  std::optional<ShadowingSpec> shadowing;  ///< Absent: no shadowing.
  FadingSpec fading;
  std::vector<Node> nodes;
  /// Per node, a measured field (radio.survey) that replaces path loss, walls and shadowing in
  /// mean_dbm; empty, or null for a node: the synthetic model. Shared, not redrawn per episode.
  std::vector<std::shared_ptr<const MeasuredField>> measured;
  void validate() const;
};

class Channel {
 public:
  /// Draws shadowing and fading for every node from `environment_seed` (node i uses sub-streams
  /// derive_seed(derive_seed(seed, Stream::kShadowing|kFading), i)).
  static Channel realize(const ChannelSpec& spec, std::uint64_t environment_seed);

  std::size_t node_count() const { return nodes_.size(); }
  const Node& node(std::size_t i) const { return nodes_[i]; }
  std::optional<std::size_t> find_node(const std::string& name) const;
  int dimensions() const { return dimensions_; }
  double wavelength_m() const { return wavelength_m_; }
  const WallMap& walls() const { return walls_; }

  double path_loss_db(std::size_t node, const Vec3& x) const;  ///< Distance-dependent loss only.
  /// The node antenna's gain towards x [dB]: 0 for an isotropic antenna (radio/antenna.hpp).
  double antenna_gain_db(std::size_t node, const Vec3& x) const;
  double wall_loss_db(std::size_t node, const Vec3& x) const;
  double shadowing_db(std::size_t node, const Vec3& x) const;
  /// The node's shadowing realisation (its probes and grid forms; radio/shadowing.hpp).
  const CorrelatedShadowing& shadowing(std::size_t node) const { return shadowing_[node]; }
  double fading_db(std::size_t node, const Vec3& x) const;
  /// Large-scale received power [dBm]: path loss, antenna, walls, shadowing; no small-scale fading. For a
  /// node with a measured field, that field's mean instead (radio/measured_field.hpp).
  double mean_dbm(std::size_t node, const Vec3& x) const;
  /// mean_dbm at every (xs[i], ys[j], z), into out[j * xs.size() + i]: the shadowing of the whole
  /// grid at once (CorrelatedShadowing::values_on_grid_db), the rest point by point. Equal to
  /// mean_dbm up to rounding; for the optimum's grid search, not for readings.
  void mean_dbm_on_grid(std::size_t node, std::span<const double> xs, std::span<const double> ys, double z,
                        std::span<double> out) const;
  /// mean_dbm at x + h e_i and x - h e_i (out[2 i], out[2 i + 1]) for the steps' axes (h and the
  /// axes from `steps`, made by shadowing(node).probe_steps): central differences with the
  /// shadowing of all of them from one pass (CorrelatedShadowing::probes_db), the rest point by
  /// point. Equal to mean_dbm there up to rounding; for the ascent metric, not for readings.
  void mean_dbm_probes(std::size_t node, const Vec3& x, const CorrelatedShadowing::ProbeSteps& steps,
                       std::span<double> out) const;
  /// The node's measured field, or null.
  const MeasuredField* measured(std::size_t node) const {
    return node < measured_.size() ? measured_[node].get() : nullptr;
  }
  /// What the antenna sees [dBm]: mean_dbm + fading. Deterministic in x.
  double received_dbm(std::size_t node, const Vec3& x) const;

 private:
  // tx power - path loss - walls + shadowing_db (no antenna, no measured field): mean_dbm's sum.
  double level_dbm(std::size_t node, const Vec3& x, double shadowing_db) const;
  std::vector<Node> nodes_;
  PathLoss path_loss_;
  WallMap walls_;
  std::vector<CorrelatedShadowing> shadowing_;
  std::vector<MultipathFading> fading_;
  std::vector<std::shared_ptr<const MeasuredField>> measured_;
  double wavelength_m_ = 0.125;
  int dimensions_ = 2;
};

}  // namespace rftaxis::radio
