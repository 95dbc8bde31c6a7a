#include "rftaxis/locate/wall_counts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "rftaxis/core/error.hpp"
#include "rftaxis/radio/walls.hpp"

namespace rftaxis::locate {
namespace {

double cross2(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// g(x) = alpha x + beta >= 0 on the row, intersected into [lo, hi].
void clip(double alpha, double beta, double& lo, double& hi) {
  if (alpha > 0.0) {
    lo = std::max(lo, -beta / alpha);
  } else if (alpha < 0.0) {
    hi = std::min(hi, -beta / alpha);
  } else if (beta < 0.0) {
    hi = -std::numeric_limits<double>::infinity();
  }
}

// scale * cross(u, P - q) at P = (x, y) as alpha x + beta:  cross(u, P - q) = -u.y x + u.x (y - q.y) + u.y q.x.
void half_plane(double scale, const Vec2& u, const Vec2& q, double y, double& lo, double& hi) {
  clip(-scale * u.y(), scale * (u.x() * (y - q.y()) + u.y() * q.x()), lo, hi);
}

}  // namespace

WallCounter::WallCounter(world::GridGeometry grid, std::vector<WallSegment> segments)
    : grid_(grid), segments_(std::move(segments)) {
  if (!(grid_.resolution_m > 0.0) || grid_.width <= 0 || grid_.height <= 0)
    throw Error("locate wall counter: the grid needs cells and a resolution > 0");
  for (const WallSegment& s : segments_) {
    if (!s.from.allFinite() || !s.to.allFinite()) throw Error("locate wall counter: wall endpoints must be finite");
    if ((s.to - s.from).norm() == 0.0) throw Error("locate wall counter: a wall has zero length");
    if (s.half_walls < 1 || s.half_walls > 2)
      throw Error("locate wall counter: a wall's weight must be 1 or 2 half walls, got " +
                  std::to_string(s.half_walls));
  }
}

int WallCounter::half_walls_brute_force(const Vec2& source, const Vec2& target) const {
  int n = 0;
  const Vec3 a(source.x(), source.y(), 0.0), b(target.x(), target.y(), 0.0);
  for (const WallSegment& s : segments_) {
    radio::Wall w;
    w.from = s.from, w.to = s.to;
    if (radio::crosses(w, a, b)) n += s.half_walls;
  }
  return n;
}

void WallCounter::half_walls_from(const Vec2& source, std::span<std::uint16_t> out) const {
  const int nx = grid_.width, ny = grid_.height;
  const double res = grid_.resolution_m;
  // Row differences: diff[iy * (nx + 1) + ix] += w where a shadow starts, -= w one past its end.
  std::vector<int> diff(static_cast<std::size_t>(ny) * static_cast<std::size_t>(nx + 1), 0);
  std::vector<int> exact;  // walls whose line holds the source: tested cell by cell
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const WallSegment& s = segments_[k];
    const Vec2 ab = s.to - s.from;
    const double side = cross2(ab, source - s.from);  // which side of the wall's line the source is on
    if (side == 0.0) {
      exact.push_back(static_cast<int>(k));
      continue;
    }
    const Vec2 sa = s.from - source, sb = s.to - source;
    const double cone = cross2(sa, sb);  // sign: orientation of the cone a, b seen from the source
    for (int iy = 0; iy < ny; ++iy) {
      const double y = grid_.origin_m.y() + (iy + 0.5) * res;
      double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
      half_plane(-side, ab, s.from, y, lo, hi);  // beyond the wall's line (or on it)
      half_plane(cone, sa, source, y, lo, hi);   // on b's side of the ray s -> a
      half_plane(-cone, sb, source, y, lo, hi);  // on a's side of the ray s -> b
      if (!(lo <= hi)) continue;
      // Cells whose centre x_c = origin + (ix + 0.5) res lies in [lo, hi].
      const double flo = std::ceil((lo - grid_.origin_m.x()) / res - 0.5);
      const double fhi = std::floor((hi - grid_.origin_m.x()) / res - 0.5);
      if (fhi < 0.0 || flo > nx - 1) continue;
      const int ix0 = flo < 0.0 ? 0 : static_cast<int>(flo);
      const int ix1 = fhi > nx - 1 ? nx - 1 : static_cast<int>(fhi);
      if (ix0 > ix1) continue;
      const std::size_t row = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx + 1);
      diff[row + ix0] += s.half_walls;
      diff[row + ix1 + 1] -= s.half_walls;
    }
  }
  for (int iy = 0; iy < ny; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx + 1);
    int run = 0;
    for (int ix = 0; ix < nx; ++ix) {
      run += diff[row + ix];
      out[grid_.linear({ix, iy})] = static_cast<std::uint16_t>(std::min(run, 65535));
    }
  }
  if (exact.empty()) return;
  const Vec3 a(source.x(), source.y(), 0.0);
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) {
      const Vec2 c = grid_.centre_of({ix, iy});
      const Vec3 b(c.x(), c.y(), 0.0);
      int n = 0;
      for (const int k : exact) {
        radio::Wall w;
        w.from = segments_[k].from, w.to = segments_[k].to;
        if (radio::crosses(w, a, b)) n += segments_[k].half_walls;
      }
      std::uint16_t& o = out[grid_.linear({ix, iy})];
      o = static_cast<std::uint16_t>(std::min<int>(o + n, 65535));
    }
}

}  // namespace rftaxis::locate
