#include "rftaxis/radio/channel.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/core/units.hpp"

namespace rftaxis::radio {

void ChannelSpec::validate() const {
  if (dimensions != 2 && dimensions != 3)
    throw Error("dimensions: must be 2 or 3, got " + std::to_string(dimensions));
  if (!(std::isfinite(frequency_hz) && frequency_hz > 0.0))
    throw Error("frequency_hz: must be > 0, got " + std::to_string(frequency_hz));
  std::visit([](const auto& m) { m.validate(); }, path_loss);
  if (shadowing) shadowing->validate();
  fading.validate();
  std::set<std::string> names;
  for (const Node& n : nodes) {
    if (n.name.empty()) throw Error("node name: must not be empty");
    if (!names.insert(n.name).second) throw Error("node name: duplicate '" + n.name + "'");
    if (!n.position.allFinite()) throw Error("node '" + n.name + "' position: must be finite");
    if (!std::isfinite(n.tx_power_dbm)) throw Error("node '" + n.name + "' tx_power_dbm: must be finite");
    if (!std::isfinite(n.height_m)) throw Error("node '" + n.name + "' height_m: must be finite");
    if (dimensions == 3 && n.height_m != 0.0)
      throw Error("node '" + n.name + "' height_m: a 3D world gives the height in position's z");
    try {
      n.antenna.validate();
    } catch (const Error& e) {
      throw Error("node '" + n.name + "' antenna " + e.what());
    }
  }
  if (measured.size() > nodes.size()) throw Error("measured: more fields than nodes");
}

Channel Channel::realize(const ChannelSpec& spec, std::uint64_t environment_seed) {
  spec.validate();
  Channel c;
  c.nodes_ = spec.nodes;
  c.path_loss_ = spec.path_loss;
  c.walls_ = WallMap(spec.walls);
  c.dimensions_ = spec.dimensions;
  c.measured_ = spec.measured;
  c.wavelength_m_ = rftaxis::wavelength_m(spec.frequency_hz);
  const std::uint64_t shadow_seed = derive_seed(environment_seed, Stream::kShadowing);
  const std::uint64_t fading_seed = derive_seed(environment_seed, Stream::kFading);
  for (std::size_t i = 0; i < spec.nodes.size(); ++i) {
    if (spec.shadowing) {
      Rng rng(derive_seed(shadow_seed, i));
      c.shadowing_.push_back(CorrelatedShadowing::realize(*spec.shadowing, spec.dimensions, rng));
    } else {
      c.shadowing_.emplace_back();
    }
    Rng rng(derive_seed(fading_seed, i));
    c.fading_.push_back(MultipathFading::realize(spec.fading, c.wavelength_m_, spec.dimensions,
                                                 spec.nodes[i].position, rng));
  }
  return c;
}

std::optional<std::size_t> Channel::find_node(const std::string& name) const {
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].name == name) return i;
  return std::nullopt;
}

double Channel::path_loss_db(std::size_t node, const Vec3& x) const {
  return radio::path_loss_db(path_loss_, (x - nodes_[node].antenna_position()).norm());
}

double Channel::antenna_gain_db(std::size_t node, const Vec3& x) const {
  const Node& n = nodes_[node];
  return n.antenna.gain_db(x - n.antenna_position());
}

double Channel::wall_loss_db(std::size_t node, const Vec3& x) const {
  return walls_.loss_db(nodes_[node].position, x);
}

double Channel::shadowing_db(std::size_t node, const Vec3& x) const {
  return shadowing_[node].value_db(x);
}

double Channel::fading_db(std::size_t node, const Vec3& x) const { return fading_[node].gain_db(x); }

double Channel::mean_dbm(std::size_t node, const Vec3& x) const {
  if (const MeasuredField* m = measured(node)) return m->mean_dbm(x);
  const double level = level_dbm(node, x, shadowing_db(node, x));
  // An isotropic antenna adds nothing: skip it, so that such a field is bit for bit the same as before.
  return nodes_[node].antenna.isotropic() ? level : level + antenna_gain_db(node, x);
}

double Channel::level_dbm(std::size_t node, const Vec3& x, double shadowing_db) const {
  return nodes_[node].tx_power_dbm - path_loss_db(node, x) - wall_loss_db(node, x) + shadowing_db;
}

void Channel::mean_dbm_on_grid(std::size_t node, std::span<const double> xs, std::span<const double> ys, double z,
                               std::span<double> out) const {
  const std::size_t nx = xs.size();
  if (out.size() != nx * ys.size()) throw std::invalid_argument("Channel::mean_dbm_on_grid: out is not xs x ys");
  if (measured(node) != nullptr || !nodes_[node].antenna.isotropic()) {
    for (std::size_t j = 0; j < ys.size(); ++j)
      for (std::size_t i = 0; i < nx; ++i) out[j * nx + i] = mean_dbm(node, Vec3(xs[i], ys[j], z));
    return;
  }
  shadowing_[node].values_on_grid_db(xs, ys, z, out);
  for (std::size_t j = 0; j < ys.size(); ++j)
    for (std::size_t i = 0; i < nx; ++i) out[j * nx + i] = level_dbm(node, Vec3(xs[i], ys[j], z), out[j * nx + i]);
}

void Channel::mean_dbm_probes(std::size_t node, const Vec3& x, const CorrelatedShadowing::ProbeSteps& steps,
                              std::span<double> out) const {
  const auto probe = [&](std::size_t j) {  // j = 2 i: x + h e_i; 2 i + 1: x - h e_i
    Vec3 p = x;
    p[static_cast<Eigen::Index>(j / 2)] += j % 2 == 0 ? steps.h : -steps.h;
    return p;
  };
  const auto count = 2 * static_cast<std::size_t>(steps.axes);
  if (measured(node) != nullptr || !nodes_[node].antenna.isotropic()) {
    for (std::size_t j = 0; j < count; ++j) out[j] = mean_dbm(node, probe(j));
    return;
  }
  shadowing_[node].probes_db(x, steps, out);
  for (std::size_t j = 0; j < count; ++j) out[j] = level_dbm(node, probe(j), out[j]);
}

double Channel::received_dbm(std::size_t node, const Vec3& x) const {
  return mean_dbm(node, x) + fading_db(node, x);
}

}  // namespace rftaxis::radio
