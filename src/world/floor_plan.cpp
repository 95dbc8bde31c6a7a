#include "rftaxis/world/floor_plan.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rftaxis/core/error.hpp"

namespace rftaxis::world {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The parameter interval [lo, hi] of the line p + t d inside a convex set; empty when lo > hi.
struct Interval {
  double lo = kInf, hi = -kInf;
  bool empty() const { return !(lo <= hi); }
  void join(const Interval& o) {
    if (o.empty()) return;
    lo = std::min(lo, o.lo), hi = std::max(hi, o.hi);
  }
  static Interval all() { return {-kInf, kInf}; }
};

// p + t d inside the disc |x - c| <= r.
Interval disc_interval(const Vec2& p, const Vec2& d, const Vec2& c, double r) {
  const Vec2 m = p - c;
  const double a = d.squaredNorm(), b = d.dot(m), cc = m.squaredNorm() - r * r;
  if (a == 0.0) return cc <= 0.0 ? Interval::all() : Interval{};
  const double disc = b * b - a * cc;
  if (disc < 0.0) return {};
  const double s = std::sqrt(disc);
  return {(-b - s) / a, (-b + s) / a};
}

// p + t d inside the slab lo <= x <= hi of one coordinate (x = p + t d).
Interval slab_interval(double p, double d, double lo, double hi) {
  if (d == 0.0) return (p >= lo && p <= hi) ? Interval::all() : Interval{};
  double t0 = (lo - p) / d, t1 = (hi - p) / d;
  if (t0 > t1) std::swap(t0, t1);
  return {t0, t1};
}

Interval intersect(const Interval& a, const Interval& b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }

// The capsule of a-b (radius r) as the union of its two end discs and its rectangle: convex, so
// the union of the three intervals along a line is one interval.
Interval capsule_interval(const Vec2& p, const Vec2& d, const Vec2& a, const Vec2& b, double r) {
  Interval out = disc_interval(p, d, a, r);
  out.join(disc_interval(p, d, b, r));
  const Vec2 ab = b - a;
  const double length = ab.norm();
  if (length > 0.0) {
    const Vec2 e = ab / length, n(-e.y(), e.x());
    const Vec2 m = p - a;
    out.join(intersect(slab_interval(m.dot(e), d.dot(e), 0.0, length), slab_interval(m.dot(n), d.dot(n), -r, r)));
  }
  return out;
}

Vec2 closest_on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

// Moving from p along d goes deeper into the capsule (or straight along its boundary does not).
bool moves_inward(const Vec2& p, const Vec2& d, const Vec2& a, const Vec2& b) {
  return d.dot(p - closest_on_segment(a, b, p)) < 0.0;
}

}  // namespace

std::optional<double> capsule_entry(const Vec2& p, const Vec2& d, const Vec2& a, const Vec2& b, double r) {
  const Interval in = capsule_interval(p, d, a, b, r);
  if (in.empty() || in.hi <= 0.0 || in.lo > 1.0) return std::nullopt;
  if (in.lo < 0.0) return moves_inward(p, d, a, b) ? std::optional<double>(0.0) : std::nullopt;
  if (!(in.hi > in.lo)) return std::nullopt;  // grazing a single point
  return in.lo;
}

FloorPlan::FloorPlan(std::vector<Barrier> barriers, const Vec3& bounds_min, const Vec3& bounds_max, int dimensions,
                     double radius_m)
    : barriers_(std::move(barriers)), min_(bounds_min), max_(bounds_max), dims_(dimensions), radius_m_(radius_m) {
  if (dims_ != 2 && dims_ != 3) throw Error("FloorPlan: dimensions must be 2 or 3");
  if (!(radius_m_ >= 0.0 && std::isfinite(radius_m_))) throw Error("robot.radius_m: must be >= 0");
  for (int i = 0; i < dims_; ++i)
    if (max_[i] - min_[i] < 2.0 * radius_m_)
      throw Error("robot.radius_m: the robot (diameter " + std::to_string(2.0 * radius_m_) +
                  " m) does not fit between the world's bounds on axis " + std::string(1, "xyz"[i]));
  if (dims_ == 2) min_.z() = -kInf, max_.z() = kInf;
  for (const auto& w : barriers_)
    if (!w.from.allFinite() || !w.to.allFinite() || std::isnan(w.z_min_m) || std::isnan(w.z_max_m))
      throw Error("FloorPlan: a barrier is not finite");
  if (barriers_.empty()) return;
  // Buckets over the barriers' capsule boxes, about one barrier per cell on average.
  Vec2 lo = Vec2::Constant(kInf), hi = Vec2::Constant(-kInf);
  for (const auto& w : barriers_) lo = lo.cwiseMin(w.from).cwiseMin(w.to), hi = hi.cwiseMax(w.from).cwiseMax(w.to);
  lo -= Vec2::Constant(radius_m_), hi += Vec2::Constant(radius_m_);
  const Vec2 extent = (hi - lo).cwiseMax(Vec2::Constant(1e-3));
  cell_m_ = std::clamp(std::sqrt(extent.prod() / static_cast<double>(barriers_.size())), 0.25, 4.0);
  cell_m_ = std::max(cell_m_, std::sqrt(extent.prod() / 1e6));  // at most ~1e6 buckets
  origin_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() / cell_m_)));
  auto cells_of = [&](const Barrier& w, auto&& emit) {
    const Vec2 blo = w.from.cwiseMin(w.to) - Vec2::Constant(radius_m_) - origin_;
    const Vec2 bhi = w.from.cwiseMax(w.to) + Vec2::Constant(radius_m_) - origin_;
    const int x0 = std::clamp(static_cast<int>(std::floor(blo.x() / cell_m_)), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>(std::floor(bhi.x() / cell_m_)), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor(blo.y() / cell_m_)), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>(std::floor(bhi.y() / cell_m_)), 0, ny_ - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) emit(static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + x);
  };
  start_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
  for (const auto& w : barriers_) cells_of(w, [&](std::size_t c) { ++start_[c + 1]; });
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  ids_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < barriers_.size(); ++i) cells_of(barriers_[i], [&](std::size_t c) { ids_[fill[c]++] = i; });
}

template <class Visit>
void FloorPlan::for_each_near(const Vec2& lo, const Vec2& hi, Visit&& visit) const {
  if (barriers_.empty()) return;
  const Vec2 a = (lo - origin_) / cell_m_, b = (hi - origin_) / cell_m_;
  if (b.x() < 0 || b.y() < 0 || a.x() >= nx_ || a.y() >= ny_) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(a.x()))), x1 = std::min(nx_ - 1, static_cast<int>(std::floor(b.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(a.y()))), y1 = std::min(ny_ - 1, static_cast<int>(std::floor(b.y())));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + x;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) visit(barriers_[ids_[k]]);
    }
}

Contact FloorPlan::sweep(const Vec3& from, const Vec3& displacement) const {
  const double length = displacement.head(dims_).norm();
  Contact out;
  if (!(length > 0.0)) return out;
  const double r = radius_m_;
  double best = kInf;
  Vec3 normal = Vec3::Zero();
  auto consider = [&](double t, const Vec3& n) {
    if (t < best) best = t, normal = n;
  };
  // Bounds: the centre stays within [min + r, max - r] on each axis.
  for (int i = 0; i < dims_; ++i) {
    const double d = displacement[i];
    if (d > 0.0) {
      const double t = (max_[i] - r - from[i]) / d;
      if (t <= 1.0) consider(std::max(t, 0.0), -Vec3::Unit(i));
    } else if (d < 0.0) {
      const double t = (min_[i] + r - from[i]) / d;
      if (t <= 1.0) consider(std::max(t, 0.0), Vec3::Unit(i));
    }
  }
  // Barriers, visited chunk by chunk along the move so that a long move looks only near its line.
  const Vec2 p = from.head<2>(), d = displacement.head<2>();
  const int chunks = std::max(1, static_cast<int>(std::ceil(d.norm() / (4.0 * cell_m_))));
  for (int k = 0; k < chunks && !(best <= static_cast<double>(k) / chunks); ++k) {
    const Vec2 a = p + (static_cast<double>(k) / chunks) * d, b = p + (static_cast<double>(k + 1) / chunks) * d;
    for_each_near(a.cwiseMin(b), a.cwiseMax(b), [&](const Barrier& w) {
      Interval in = capsule_interval(p, d, w.from, w.to, r);
      bool z_last = false;
      if (dims_ == 3) {
        const Interval z = slab_interval(from.z(), displacement.z(), w.z_min_m - r, w.z_max_m + r);
        z_last = z.lo > in.lo;
        in = intersect(in, z);
      }
      if (in.empty() || in.hi <= 0.0 || in.lo > 1.0 || !(in.hi > in.lo)) return;
      double t = in.lo;
      if (t < 0.0) {  // starts inside (only ever at a contact, within rounding): blocked if going deeper
        if (z_last ? (displacement.z() * (from.z() - 0.5 * (w.z_min_m + w.z_max_m)) >= 0.0)
                   : !moves_inward(p, d, w.from, w.to))
          return;
        t = 0.0;
      }
      if (t >= best) return;
      const Vec3 at = from + t * displacement;
      Vec3 n = Vec3::Zero();
      if (z_last) {
        n.z() = at.z() >= 0.5 * (w.z_min_m + w.z_max_m) ? 1.0 : -1.0;
      } else {
        const Vec2 away = at.head<2>() - closest_on_segment(w.from, w.to, at.head<2>());
        const double norm = away.norm();
        n.head<2>() = norm > 0.0 ? Vec2(away / norm) : Vec2(-d / d.norm());
      }
      consider(t, n);
    });
  }
  if (best > 1.0) return out;
  out.blocked = true;
  out.fraction = std::max(0.0, best - skin_m / length);
  out.normal = normal;
  return out;
}

double FloorPlan::clearance_m(const Vec3& p, double reach_m) const {
  double c = kInf;
  for (int i = 0; i < dims_; ++i) c = std::min({c, p[i] - min_[i], max_[i] - p[i]});
  if (barriers_.empty()) return c;
  const double reach = std::max(reach_m, 1e-9);
  const Vec2 q = p.head<2>();
  for_each_near(q - Vec2::Constant(reach), q + Vec2::Constant(reach), [&](const Barrier& w) {
    if (dims_ == 3 && (p.z() < w.z_min_m - radius_m_ || p.z() > w.z_max_m + radius_m_)) return;
    c = std::min(c, (q - closest_on_segment(w.from, w.to, q)).norm());
  });
  return c;
}

int FloorPlan::crossings(const Vec3& a, const Vec3& b) const {
  const Vec2 p = a.head<2>(), q = b.head<2>();
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  std::vector<std::size_t> crossed;  // a barrier sits in several buckets: count it once
  for_each_near(p.cwiseMin(q), p.cwiseMax(q), [&](const Barrier& w) {
    const Vec2 r = q - p, s = w.to - w.from;
    const double denom = cross(r, s);
    if (denom == 0.0) return;  // parallel
    const double t = cross(w.from - p, s) / denom, u = cross(w.from - p, r) / denom;
    if (!(t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0)) return;
    if (dims_ == 3) {
      const double z = a.z() + t * (b.z() - a.z());
      if (z < w.z_min_m || z > w.z_max_m) return;
    }
    crossed.push_back(static_cast<std::size_t>(&w - barriers_.data()));
  });
  std::sort(crossed.begin(), crossed.end());
  return static_cast<int>(std::unique(crossed.begin(), crossed.end()) - crossed.begin());
}

}  // namespace rftaxis::world
