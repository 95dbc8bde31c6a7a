#include "rftaxis/seek/objective.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace rftaxis::seek {

optim::Sense sense(const Objective& objective) {
  return std::holds_alternative<SeekObjective>(objective) ? optim::Sense::kMaximize : optim::Sense::kMinimize;
}

double combine(const Objective& objective, double f_a_dbm, double f_b_dbm) {
  if (std::holds_alternative<SeekObjective>(objective)) return f_a_dbm;
  const double floor = std::get<BridgeObjective>(objective).floor_dbm;
  const double f1 = std::max(0.0, f_a_dbm - floor), f2 = std::max(0.0, f_b_dbm - floor);
  return std::abs(f1 - f2) - std::abs(f1 + f2);
}

double large_scale_value(const Objective& objective, const radio::Channel& channel, const Vec3& x) {
  if (const auto* s = std::get_if<SeekObjective>(&objective)) return channel.mean_dbm(s->node, x);
  const auto& b = std::get<BridgeObjective>(objective);
  return combine(objective, channel.mean_dbm(b.a, x), channel.mean_dbm(b.b, x));
}

Vec3 large_scale_optimum(const Objective& objective, const radio::Channel& channel, const Vec3& lo, const Vec3& hi,
                         int dims, double resolution_m) {
  if (const auto* s = std::get_if<SeekObjective>(&objective)) return channel.node(s->node).position;
  // Minimise g on a grid (z at every resolution step too in 3D), then refine by pattern search.
  // The grid's fields come a layer at a time (Channel::mean_dbm_on_grid: equal to mean_dbm up to
  // rounding), the refinement's point by point.
  auto g = [&](const Vec3& x) { return large_scale_value(objective, channel, x); };
  const auto& bridge = std::get<BridgeObjective>(objective);
  Vec3 best = lo;
  double best_g = std::numeric_limits<double>::infinity();
  const double step = resolution_m;
  std::vector<double> xs, ys;
  for (double x = lo.x(); x <= hi.x(); x += step) xs.push_back(x);
  for (double y = lo.y(); y <= hi.y(); y += step) ys.push_back(y);
  std::vector<double> fa(xs.size() * ys.size()), fb(fa.size());
  const int nz = dims == 3 ? std::max(1, static_cast<int>((hi.z() - lo.z()) / (4 * step))) : 0;
  for (int iz = 0; iz <= nz; ++iz) {
    const double z = dims == 3 ? lo.z() + (hi.z() - lo.z()) * iz / std::max(1, nz) : 0.0;
    channel.mean_dbm_on_grid(bridge.a, xs, ys, z, fa);
    channel.mean_dbm_on_grid(bridge.b, xs, ys, z, fb);
    for (std::size_t j = 0; j < ys.size(); ++j)
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const double v = combine(objective, fa[j * xs.size() + i], fb[j * xs.size() + i]);
        if (v < best_g) best_g = v, best = Vec3(xs[i], ys[j], z);
      }
  }
  for (double h = step / 2; h > 1e-4; h /= 2) {
    bool improved = true;
    while (improved) {
      improved = false;
      for (int axis = 0; axis < dims; ++axis)
        for (double sign : {-1.0, 1.0}) {
          Vec3 p = best;
          p[axis] = std::clamp(p[axis] + sign * h, lo[axis], hi[axis]);
          const double v = g(p);
          if (v < best_g) best_g = v, best = p, improved = true;
        }
    }
  }
  return best;
}

namespace {

// The large-scale value at x and at x +- h e_i (i < dims), for the ascent's central differences:
// at x exactly large_scale_value, at the probes Channel::mean_dbm_probes (the shadowing of all
// 2 dims of them from one pass; equal to the point values up to rounding).
class ProbedValue {
 public:
  ProbedValue(const Objective& objective, const radio::Channel& channel, double h, int dims)
      : objective_(objective), channel_(channel), dims_(dims) {
    if (const auto* s = std::get_if<SeekObjective>(&objective)) {
      nodes_ = {s->node};
    } else {
      const auto& b = std::get<BridgeObjective>(objective);
      nodes_ = {b.a, b.b};
    }
    for (const std::size_t n : nodes_) steps_.push_back(channel.shadowing(n).probe_steps(h, dims));
  }

  // out[0]: at x; out[1 + 2i]: at x + h e_i; out[2 + 2i]: at x - h e_i.
  void at(const Vec3& x, std::array<double, 7>& out) const {
    std::array<std::array<double, 7>, 2> node_dbm{};
    for (std::size_t k = 0; k < nodes_.size(); ++k) {
      node_dbm[k][0] = channel_.mean_dbm(nodes_[k], x);
      channel_.mean_dbm_probes(nodes_[k], x, steps_[k], std::span<double>(node_dbm[k]).subspan(1));
    }
    for (int j = 0; j <= 2 * dims_; ++j) {
      const auto i = static_cast<std::size_t>(j);
      out[i] = nodes_.size() == 1 ? node_dbm[0][i] : combine(objective_, node_dbm[0][i], node_dbm[1][i]);
    }
  }

 private:
  const Objective& objective_;
  const radio::Channel& channel_;
  int dims_;
  std::vector<std::size_t> nodes_;
  std::vector<radio::CorrelatedShadowing::ProbeSteps> steps_;
};

}  // namespace

Ascent large_scale_ascent(const Objective& objective, const radio::Channel& channel, const Vec3& start,
                          const world::FloorPlan& floor, const Vec3& target, double stop_within_m, double step_m,
                          double max_path_m) {
  const int dims = floor.dimensions();
  const double ascend = sense(objective) == optim::Sense::kMaximize ? 1.0 : -1.0;
  const double h = 0.5 * step_m;
  // The value at x and its central-difference probes, from one pass over the shadowing.
  const ProbedValue probed(objective, channel, h, dims);
  std::array<double, 7> f{};
  Vec3 x = start, best_x = start;
  probed.at(x, f);
  double best = ascend * f[0];
  int since_best = 0;
  double path = 0.0;
  while (path < max_path_m && since_best < 40) {
    if ((x - target).norm() <= stop_within_m) return {x, path, true};
    Vec3 g = Vec3::Zero();
    for (int i = 0; i < dims; ++i)
      g[i] = (ascend * f[static_cast<std::size_t>(1 + 2 * i)] - ascend * f[static_cast<std::size_t>(2 + 2 * i)]) /
             (2.0 * h);
    if (!(g.norm() > 1e-9)) break;  // flat: no gradient to follow
    // The step, and where contact stops it, the rest slid along the obstacle's tangent plane.
    Vec3 step = step_m * g / g.norm();
    const Vec3 before = x;
    for (int slide = 0; slide < 2; ++slide) {
      const world::Contact c = floor.sweep(x, step);
      x += c.fraction * step;
      if (!c.blocked) break;
      step = (1.0 - c.fraction) * step;
      step -= step.dot(c.normal) * c.normal;
    }
    const double moved = (x - before).norm();
    path += moved;
    if (moved < 1e-9) break;  // pressed into a corner: stuck
    probed.at(x, f);
    const double v = ascend * f[0];
    if (v > best) best = v, best_x = x, since_best = 0;
    else ++since_best;
  }
  return {best_x, path, (best_x - target).norm() <= stop_within_m};
}

}  // namespace rftaxis::seek
