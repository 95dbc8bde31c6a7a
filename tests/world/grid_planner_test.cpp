#include "rftaxis/world/grid_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <thread>
#include <vector>

#include "rftaxis/core/error.hpp"

namespace rftaxis::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = std::numbers::sqrt2;
// 1 / cos(pi / 8): the octile metric's worst stretch of a straight Euclidean segment (at 22.5 deg:
// max(a, b) + (sqrt2 - 1) min(a, b) over sqrt(a^2 + b^2) peaks at b / a = tan(pi / 8)).
constexpr double kOctileStretch = 1.0823922002923940;
// Rounding slack for sums of a few hundred metre-scale doubles; not a modelling tolerance.
constexpr double kRound = 1e-9;

// ---- test grids ----

struct TestGrid {
  Costmap map;
  TestGrid(int w, int h, double res, const Vec2& origin = Vec2::Zero()) {
    map.geometry.origin_m = origin;
    map.geometry.resolution_m = res;
    map.geometry.width = w;
    map.geometry.height = h;
    map.blocked.assign(map.geometry.size(), 0);
  }
  /// Blocks cells x0..x1, y0..y1 (inclusive).
  void block(int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) map.blocked[map.geometry.linear({x, y})] = 1;
  }
  void unblock(int x0, int y0, int x1, int y1) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) map.blocked[map.geometry.linear({x, y})] = 0;
  }
  bool blocked(int x, int y) const { return map.is_blocked({x, y}); }
  /// World point at cell coordinates (u, v) (cell units from the origin).
  Vec2 at(double u, double v) const { return map.geometry.origin_m + map.geometry.resolution_m * Vec2(u, v); }
};

// ---- independent reference implementations ----

// Does the segment p-q pass through the interior of cell c? Liang-Barsky clipping against c's
// square shrunk by 1e-7 cells on each side: touching a blocked cell's edge or corner (which the
// planner itself refuses, being conservative) is not passing through it, and the shrink keeps the
// check clear of rounding at exact contact.
// Segment p-q meets the closed box [lo, hi] (Liang-Barsky).
bool segment_meets_box(const Vec2& p, const Vec2& q, const Vec2& lo, const Vec2& hi) {
  double t0 = 0, t1 = 1;
  const Vec2 d = q - p;
  for (int axis = 0; axis < 2; ++axis) {
    if (d[axis] == 0) {
      if (p[axis] < lo[axis] || p[axis] > hi[axis]) return false;
      continue;
    }
    double ta = (lo[axis] - p[axis]) / d[axis], tb = (hi[axis] - p[axis]) / d[axis];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool segment_enters_cell(const GridGeometry& geo, const Vec2& p, const Vec2& q, int cx, int cy) {
  const double e = 1e-7 * geo.resolution_m;
  const Vec2 lo = geo.origin_m + geo.resolution_m * Vec2(cx, cy) + Vec2(e, e);
  const Vec2 hi = geo.origin_m + geo.resolution_m * Vec2(cx + 1, cy + 1) - Vec2(e, e);
  return segment_meets_box(p, q, lo, hi);
}

bool segment_hits_blocked(const TestGrid& g, const Vec2& p, const Vec2& q) {
  const GridGeometry& geo = g.map.geometry;
  for (int y = 0; y < geo.height; ++y)
    for (int x = 0; x < geo.width; ++x)
      if (g.blocked(x, y) && segment_enters_cell(geo, p, q, x, y)) return true;
  // Outside the grid is blocked too: every point must lie in the grid's closed rectangle.
  const auto inside = [&](const Vec2& r) {
    const Vec2 lo = geo.origin_m, hi = geo.max_m();
    const double e = 1e-9;
    return r.x() >= lo.x() - e && r.y() >= lo.y() - e && r.x() <= hi.x() + e && r.y() <= hi.y() + e;
  };
  return !inside(p) || !inside(q);
}

// The 8 moves of the planner's graph: a diagonal only when both orthogonal neighbours are free.
bool move_ok(const TestGrid& g, int x, int y, int dx, int dy) {
  if (g.blocked(x + dx, y + dy)) return false;
  return dx == 0 || dy == 0 || (!g.blocked(x + dx, y) && !g.blocked(x, y + dy));
}

/// BFS over the 8-connected graph: which cells the cell (sx, sy) reaches.
std::vector<bool> bfs_reach(const TestGrid& g, int sx, int sy) {
  const GridGeometry& geo = g.map.geometry;
  std::vector<bool> seen(geo.size(), false);
  if (g.blocked(sx, sy)) return seen;
  std::deque<CellIndex> queue{{sx, sy}};
  seen[geo.linear({sx, sy})] = true;
  while (!queue.empty()) {
    const CellIndex c = queue.front();
    queue.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !move_ok(g, c.x, c.y, dx, dy)) continue;
        const CellIndex n{c.x + dx, c.y + dy};
        if (!seen[geo.linear(n)]) {
          seen[geo.linear(n)] = true;
          queue.push_back(n);
        }
      }
  }
  return seen;
}

/// The free cell whose centre is nearest p among `allowed` (brute force), with the distance to the
/// second nearest, so a caller can tell a clear winner from a near tie.
struct Nearest {
  CellIndex cell;
  double d_m = kInf, second_m = kInf;
};
Nearest brute_nearest(const TestGrid& g, const Vec2& p, const std::vector<bool>& allowed) {
  const GridGeometry& geo = g.map.geometry;
  Nearest best;
  for (int y = 0; y < geo.height; ++y)
    for (int x = 0; x < geo.width; ++x) {
      if (!allowed[geo.linear({x, y})]) continue;
      const double d = (geo.centre_of({x, y}) - p).norm();
      if (d < best.d_m) {
        best.second_m = best.d_m;
        best.d_m = d;
        best.cell = {x, y};
      } else if (d < best.second_m) {
        best.second_m = d;
      }
    }
  return best;
}
std::vector<bool> free_cells(const TestGrid& g) {
  std::vector<bool> f(g.map.geometry.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = g.map.blocked[i] == 0;
  return f;
}

/// (a + b sqrt2) < (c + d sqrt2), exactly, in integers.
bool octile_less(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  const std::int64_t da = a - c, db = d - b;  // is da < db * sqrt2 ?
  if (da < 0 && db >= 0) return true;
  if (da >= 0 && db <= 0) return false;
  if (da >= 0) return da * da < 2 * db * db;  // db > 0
  return da * da > 2 * db * db;               // da < 0, db < 0
}

/// Bellman-Ford over (orthogonal, diagonal) move counts, compared exactly; distance as the planner
/// documents it: resolution * (n_orth + n_diag sqrt2), one fma.
std::vector<double> bellman_ford(const TestGrid& g, int sx, int sy) {
  const GridGeometry& geo = g.map.geometry;
  const std::size_t n = geo.size();
  std::vector<std::int64_t> a(n, -1), b(n, -1);
  a[geo.linear({sx, sy})] = 0;
  b[geo.linear({sx, sy})] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < geo.height; ++y)
      for (int x = 0; x < geo.width; ++x) {
        const std::size_t i = geo.linear({x, y});
        if (a[i] < 0) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || g.blocked(x, y) || !move_ok(g, x, y, dx, dy)) continue;
            const std::size_t j = geo.linear({x + dx, y + dy});
            const bool diag = dx != 0 && dy != 0;
            const std::int64_t na = a[i] + (diag ? 0 : 1), nb = b[i] + (diag ? 1 : 0);
            if (a[j] < 0 || octile_less(na, nb, a[j], b[j])) {
              a[j] = na;
              b[j] = nb;
              changed = true;
            }
          }
      }
  }
  std::vector<double> d(n, kInf);
  for (std::size_t i = 0; i < n; ++i)
    if (a[i] >= 0) d[i] = geo.resolution_m * std::fma(static_cast<double>(b[i]), kSqrt2, static_cast<double>(a[i]));
  return d;
}

/// Every segment of a planned path stays out of blocked cells; from and to exact.
void expect_clear_path(const TestGrid& g, const std::vector<Vec2>& path, const Vec2& from, const Vec2& to,
                       bool from_blocked = false) {
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), from);
  EXPECT_EQ(path.back(), to);
  for (std::size_t i = from_blocked ? 1 : 0; i + 1 < path.size(); ++i) {
    EXPECT_FALSE(segment_hits_blocked(g, path[i], path[i + 1]))
        << "segment " << i << " (" << path[i].transpose() << ") -> (" << path[i + 1].transpose() << ")";
  }
}

// ---- empty grid ----

TEST(GridPlanner, OctileStretchConstant) {
  EXPECT_DOUBLE_EQ(kOctileStretch, 1.0 / std::cos(std::numbers::pi / 8.0));
  const double t = std::tan(std::numbers::pi / 8.0);  // the worst direction (1, t)
  EXPECT_DOUBLE_EQ((1.0 + (kSqrt2 - 1.0) * t) / std::hypot(1.0, t), kOctileStretch);
}

TEST(GridPlanner, EmptyGridPlansTheStraightSegment) {
  const TestGrid g(600, 400, 0.05, Vec2(-3.0, 1.5));
  const GridPlanner planner(g.map);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> ux(-3.0, 27.0), uy(1.5, 21.5);
  for (int k = 0; k < 50; ++k) {
    const Vec2 a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    const auto path = planner.plan(a, b);
    ASSERT_TRUE(path);
    ASSERT_EQ(path->size(), 2u);
    EXPECT_EQ(path->front(), a);
    EXPECT_EQ(path->back(), b);
    EXPECT_NEAR(path_length_m(*path), (b - a).norm(), kRound);
    const auto geo = planner.geodesic_to_disc_m(a, b, 0.5);
    ASSERT_TRUE(geo);
    EXPECT_NEAR(*geo, std::max(0.0, (b - a).norm() - 0.5), kRound);
  }
  const Vec2 a(1.0, 2.0);
  const auto same = planner.plan(a, a);
  ASSERT_TRUE(same);
  EXPECT_EQ(path_length_m(*same), 0.0);
  EXPECT_EQ(planner.geodesic_to_disc_m(a, Vec2(1.3, 2.0), 0.5), 0.0);
}

// ---- hand-made grids with exact geodesics ----
//
// Resolution r = 0.1 m. The free region is a union of closed cells; its Euclidean geodesic wraps
// the convex corners P_i of the blocked cells, so it is the polyline A, P_1 .. P_n, B.
//
// Planner bound: the planner's path lies in free cells, so its length L >= exact. It bends at cell
// centres: putting each bend at the centre Q_i of the free cell touching P_i diagonally (|P_i Q_i| =
// delta = r sqrt2 / 2; each polyline piece A-Q_1, Q_i-Q_{i+1}, Q_n-B stays in free cells on these
// grids) changes each of the two segments meeting at the bend by at most delta (triangle
// inequality): L <= exact + n * 2 delta = exact + n sqrt2 r.
//
// Dijkstra bound (from the centre of A's cell to the centre of B's, A and B chosen at centres):
// exact <= d (the move sequence is a polyline in free cells) and, going via the same Q_i with each
// piece inside one rectangle of free cells (where a monotone staircase stays),
// d <= sum octile(Q_i, Q_{i+1}) <= (exact + n sqrt2 r) / cos(pi/8).

struct Case {
  TestGrid grid;
  Vec2 a, b;
  double exact_m;
  int bends;
};

void check_case(const Case& c) {
  const GridPlanner planner(c.grid.map);
  const double res = c.grid.map.geometry.resolution_m;
  const auto path = planner.plan(c.a, c.b);
  ASSERT_TRUE(path);
  expect_clear_path(c.grid, *path, c.a, c.b);
  const double length = path_length_m(*path);
  EXPECT_GE(length, c.exact_m - kRound);
  EXPECT_LE(length, c.exact_m + c.bends * kSqrt2 * res + kRound);

  const auto d = planner.distances_from(c.a);
  const double d_ab = d[c.grid.map.geometry.linear(c.grid.map.geometry.cell_of(c.b))];
  EXPECT_GE(d_ab, c.exact_m - kRound);
  EXPECT_LE(d_ab, (c.exact_m + c.bends * kSqrt2 * res) * kOctileStretch + kRound);

  // The reverse direction obeys the same bounds.
  const auto back = planner.plan(c.b, c.a);
  ASSERT_TRUE(back);
  expect_clear_path(c.grid, *back, c.b, c.a);
  EXPECT_GE(path_length_m(*back), c.exact_m - kRound);
  EXPECT_LE(path_length_m(*back), c.exact_m + c.bends * kSqrt2 * res + kRound);

  // Scoring: the way into a disc of radius rho around B, rho shorter than the last straight piece,
  // is the path cut rho before B.
  const double rho = 0.3;
  const auto geo = planner.geodesic_to_disc_m(c.a, c.b, rho);
  ASSERT_TRUE(geo);
  EXPECT_GE(*geo, c.exact_m - rho - kRound);
  EXPECT_LE(*geo, c.exact_m - rho + c.bends * kSqrt2 * res + kRound);
}

TEST(GridPlanner, WallWithGapMatchesExactGeodesic) {
  // 60 x 40 cells; a wall x in [3.0, 3.2] m (columns 30-31), gap y in [1.0, 1.5] m (rows 10-14).
  // A and B above the gap on either side: the geodesic drops to corner P1 = (3.0, 1.5), runs along
  // the gap's top edge to P2 = (3.2, 1.5) and climbs to B.
  Case c{TestGrid(60, 40, 0.1, Vec2(-2.0, 0.5)), {}, {}, 0, 2};
  c.grid.block(30, 0, 31, 39);
  c.grid.unblock(30, 10, 31, 14);
  c.a = c.grid.at(10.5, 30.5);
  c.b = c.grid.at(50.5, 33.5);
  const Vec2 p1 = c.grid.at(30, 15), p2 = c.grid.at(32, 15);
  c.exact_m = (p1 - c.a).norm() + (p2 - p1).norm() + (c.b - p2).norm();
  check_case(c);
}

TEST(GridPlanner, LShapedCorridorMatchesExactGeodesic) {
  // Free: a horizontal arm y in [0, 1] m (rows 0-9) and a vertical arm x in [3, 4] m (columns
  // 30-39); the geodesic from the horizontal arm's far end to the vertical arm's top bends once, at
  // the inner corner P = (3.0, 1.0).
  Case c{TestGrid(40, 40, 0.1, Vec2(5.0, -1.0)), {}, {}, 0, 1};
  c.grid.block(0, 10, 29, 39);
  c.a = c.grid.at(0.5, 5.5);
  c.b = c.grid.at(35.5, 39.5);
  const Vec2 p = c.grid.at(30, 10);
  c.exact_m = (p - c.a).norm() + (c.b - p).norm();
  check_case(c);
}

TEST(GridPlanner, UTurnMatchesExactGeodesic) {
  // Free: bottom arm rows 0-9, top arm rows 20-29, connector columns 30-39; the divider (columns
  // 0-29, rows 10-19) forces two bends, at P1 = (3.0, 1.0) and P2 = (3.0, 2.0).
  Case c{TestGrid(40, 30, 0.1), {}, {}, 0, 2};
  c.grid.block(0, 10, 29, 19);
  c.a = c.grid.at(0.5, 0.5);
  c.b = c.grid.at(2.5, 27.5);
  const Vec2 p1 = c.grid.at(30, 10), p2 = c.grid.at(30, 20);
  c.exact_m = (p1 - c.a).norm() + (p2 - p1).norm() + (c.b - p2).norm();
  check_case(c);
}

TEST(GridPlanner, RectangularObstacleMatchesVisibilityGraphGeodesic) {
  // One blocked rectangle R in a 120 x 80 grid (r = 0.1 m), clear of the border. The exact
  // geodesic is the shortest path in the visibility graph of A, B and R's four corners (exact for
  // one convex obstacle); each corner it wraps is a bend, bounded as above: the centre Q diagonally
  // outside a wrapped corner lies strictly beyond the tangent through it, so the pieces via the Q_i
  // stay clear. Random rectangles and end points, fixed seed.
  const auto crosses_open_box = [](const Vec2& p, const Vec2& q, const Vec2& lo, const Vec2& hi) {
    double t0 = 0, t1 = 1;
    const Vec2 d = q - p;
    for (int axis = 0; axis < 2; ++axis) {
      const double l = lo[axis] + 1e-9, h = hi[axis] - 1e-9;
      if (d[axis] == 0) {
        if (p[axis] <= l || p[axis] >= h) return false;
        continue;
      }
      double ta = (l - p[axis]) / d[axis], tb = (h - p[axis]) / d[axis];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 >= t1) return false;
    }
    return true;
  };
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> ux(10, 90), uy(10, 50), len_x(1, 40), len_y(1, 30);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int wrapped = 0;
  for (int trial = 0; trial < 400; ++trial) {
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    TestGrid g(120, 80, 0.1, Vec2(-4.0, 7.0));
    const int x0 = ux(rng), y0 = uy(rng), x1 = std::min(117, x0 + len_x(rng)), y1 = std::min(77, y0 + len_y(rng));
    g.block(x0, y0, x1, y1);
    const GridPlanner planner(g.map);
    // A left of R, B right of it (or below / above), both in R's band widened by 10 cells: most
    // pairs must go round R.
    const bool across_x = u01(rng) < 0.5;
    const auto coord = [&](double lo_c, double hi_c) { return lo_c + (hi_c - lo_c) * u01(rng); };
    const double ya = y0 - 10, yb = std::min(80, y1 + 11), xa = x0 - 10, xb = std::min(120, x1 + 11);
    const Vec2 a = across_x ? g.at(coord(0, x0), coord(ya, yb)) : g.at(coord(xa, xb), coord(0, y0));
    const Vec2 b = across_x ? g.at(coord(x1 + 1, 120), coord(ya, yb)) : g.at(coord(xa, xb), coord(y1 + 1, 80));
    const Vec2 lo = g.at(x0, y0), hi = g.at(x1 + 1, y1 + 1);
    const std::vector<Vec2> v = {a, b, lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
    std::vector<double> dist(v.size(), kInf);
    std::vector<int> hops(v.size(), 0);
    std::vector<bool> done(v.size(), false);
    dist[0] = 0;
    for (std::size_t it = 0; it < v.size(); ++it) {
      std::size_t i = v.size();
      for (std::size_t j = 0; j < v.size(); ++j)
        if (!done[j] && (i == v.size() || dist[j] < dist[i])) i = j;
      done[i] = true;
      for (std::size_t j = 0; j < v.size(); ++j) {
        if (done[j] || crosses_open_box(v[i], v[j], lo, hi)) continue;
        if (dist[i] + (v[j] - v[i]).norm() < dist[j]) {
          dist[j] = dist[i] + (v[j] - v[i]).norm();
          hops[j] = hops[i] + 1;
        }
      }
    }
    const int bends = hops[1] - 1;
    wrapped += bends > 0 ? 1 : 0;
    const auto path = planner.plan(a, b);
    ASSERT_TRUE(path);
    expect_clear_path(g, *path, a, b);
    const double length = path_length_m(*path);
    EXPECT_GE(length, dist[1] - kRound);
    EXPECT_LE(length, dist[1] + bends * kSqrt2 * g.map.geometry.resolution_m + kRound) << "bends " << bends;
  }
  EXPECT_GT(wrapped, 200);
}

TEST(GridPlanner, NeverTouchesABlockedCellNotEvenAtACorner) {
  // r = 0.25 m, origin 0: every coordinate below is exact in binary, so contact is exact contact.
  TestGrid g(12, 12, 0.25);
  g.block(5, 5, 5, 5);
  const GridPlanner planner(g.map);
  const auto straight = [&](const Vec2& a, const Vec2& b) {
    const auto path = planner.plan(a, b);
    return path && path->size() == 2;
  };
  // x + y = 10 (cells) touches the blocked cell [5, 6]^2 only at its corner (5, 5).
  EXPECT_FALSE(straight(g.at(3.5, 6.5), g.at(6.5, 3.5)));
  EXPECT_TRUE(straight(g.at(3.5, 6.4), g.at(6.4, 3.5)));  // passes just below the corner
  // Along its bottom edge y = 5, and just below it.
  EXPECT_FALSE(straight(g.at(3.25, 5.0), g.at(7.75, 5.0)));
  EXPECT_TRUE(straight(g.at(3.25, 4.75), g.at(7.75, 4.75)));
  // Along the grid's own edge (outside is blocked).
  EXPECT_FALSE(straight(g.at(0.0, 1.5), g.at(0.0, 8.5)));
}

TEST(GridPlanner, StraightIffTheClosedSupercoverIsFree) {
  // plan() returns the bare segment exactly when no blocked cell's closed square meets it (brute
  // force over all cells, closed Liang-Barsky), but for grid moves; end points at centres (whose
  // segments can pass exactly through lattice points), on grid lines and at random; r = 0.5 m and
  // origin (-2, 1) so that cell coordinates are exact.
  const auto meets_closed = segment_meets_box;
  int straight = 0, bent = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(9000 + seed);
    std::uniform_int_distribution<int> uw(5, 40), uh(5, 40);
    TestGrid g(uw(rng), uh(rng), 0.5, Vec2(-2.0, 1.0));
    const int w = g.map.geometry.width, h = g.map.geometry.height;
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const double density = 0.02 + 0.15 * u01(rng);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (u01(rng) < density) g.block(x, y, x, y);
    const GridPlanner planner(g.map);
    std::uniform_int_distribution<int> ix(0, w - 1), iy(0, h - 1);
    for (int k = 0; k < 200; ++k) {
      const auto pick = [&]() -> Vec2 {
        switch (k % 3) {
          case 0:
            return {ix(rng) + 0.5, iy(rng) + 0.5};
          case 1:
            return {static_cast<double>(ix(rng)), iy(rng) + u01(rng)};  // on a vertical grid line
          default:
            return {w * u01(rng), h * u01(rng)};
        }
      };
      const Vec2 ua = pick(), ub = pick();
      if (g.blocked(static_cast<int>(ua.x()), static_cast<int>(ua.y())) ||
          g.blocked(static_cast<int>(ub.x()), static_cast<int>(ub.y())))
        continue;
      bool clear = true;
      for (int y = -1; y <= h && clear; ++y)
        for (int x = -1; x <= w && clear; ++x)
          if (g.blocked(x, y) && meets_closed(ua, ub, Vec2(x, y), Vec2(x + 1, y + 1))) clear = false;
      const auto path = planner.plan(g.at(ua.x(), ua.y()), g.at(ub.x(), ub.y()));
      const bool got = path && path->size() == 2;
      // A grid move (same or neighbouring cells) is always allowed: it stays in a free 2 x 2 block,
      // touching a blocked cell only when an end point already lies on that cell's edge.
      const bool neighbours = std::abs(std::floor(ua.x()) - std::floor(ub.x())) <= 1 &&
                              std::abs(std::floor(ua.y()) - std::floor(ub.y())) <= 1;
      if (clear || !neighbours) {
        EXPECT_EQ(got, clear) << "seed " << seed << " (" << ua.transpose() << ") -> (" << ub.transpose() << ")";
      }
      (clear ? straight : bent) += 1;
    }
  }
  EXPECT_GT(straight, 1000);
  EXPECT_GT(bent, 1000);
}

// ---- random maze-like grids ----

TestGrid random_grid(std::mt19937_64& rng, int max_w, int max_h) {
  std::uniform_int_distribution<int> uw(4, max_w), uh(4, max_h);
  const int w = uw(rng), h = uh(rng);
  const std::vector<double> resolutions = {0.05, 0.1, 0.25};
  std::uniform_int_distribution<std::size_t> ur(0, resolutions.size() - 1);
  std::uniform_real_distribution<double> uo(-5.0, 5.0), u01(0.0, 1.0);
  TestGrid g(w, h, resolutions[ur(rng)], Vec2(uo(rng), uo(rng)));
  // Walls with gaps (maze-like), then scattered blocks.
  std::uniform_int_distribution<int> walls(0, 4);
  for (int k = walls(rng); k > 0; --k) {
    const bool vertical = u01(rng) < 0.5;
    const int len = vertical ? h : w, across = vertical ? w : h;
    const int at = std::uniform_int_distribution<int>(0, across - 1)(rng);
    const int gap = std::uniform_int_distribution<int>(0, len - 1)(rng);
    const int gap_w = std::uniform_int_distribution<int>(0, 3)(rng);
    for (int i = 0; i < len; ++i) {
      if (i >= gap && i < gap + gap_w) continue;
      if (vertical)
        g.block(at, i, at, i);
      else
        g.block(i, at, i, at);
    }
  }
  const double density = 0.05 + 0.35 * u01(rng);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (u01(rng) < density) g.block(x, y, x, y);
  return g;
}

/// A uniform point inside cell c.
Vec2 point_in(const TestGrid& g, const CellIndex& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.001, 0.999);
  return g.at(c.x + u(rng), c.y + u(rng));
}

TEST(GridPlanner, RandomMazesPathsAreClearAndExistIffConnected) {
  int planned = 0, refused = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    const TestGrid g = random_grid(rng, 40, 30);
    const GridGeometry& geo = g.map.geometry;
    const GridPlanner planner(g.map);
    std::uniform_int_distribution<int> ux(0, geo.width - 1), uy(0, geo.height - 1);
    for (int pair = 0; pair < 10; ++pair) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " pair " << pair);
      CellIndex cs{ux(rng), uy(rng)}, ct{ux(rng), uy(rng)};
      const bool start_in_block = pair % 5 == 4;  // a robot drifted into the inflation zone
      int tries = 0;
      while ((g.blocked(cs.x, cs.y) != start_in_block || g.blocked(ct.x, ct.y)) && ++tries < 1000) {
        cs = {ux(rng), uy(rng)};
        ct = {ux(rng), uy(rng)};
      }
      if (tries >= 1000) continue;
      const Vec2 from = point_in(g, cs, rng), to = point_in(g, ct, rng);
      // Where the robot starts planning: its cell, or the nearest free one when blocked.
      CellIndex s = cs;
      if (start_in_block) s = brute_nearest(g, from, free_cells(g)).cell;
      const bool connected = bfs_reach(g, s.x, s.y)[geo.linear(ct)];
      const auto path = planner.plan(from, to);
      ASSERT_EQ(path.has_value(), connected);
      EXPECT_EQ(planner.reachable(from, to), connected);
      if (!path) {
        ++refused;
        EXPECT_FALSE(planner.geodesic_to_disc_m(from, to, 0.0));
        continue;
      }
      ++planned;
      expect_clear_path(g, *path, from, to, start_in_block);
      if (start_in_block) {
        EXPECT_EQ((*path)[1], geo.centre_of(s));
      }
      // No worse than the 8-connected grid path (what A* on the octile graph would drive):
      // from -> c_s, the d(s, t) move sequence, c_t -> to, each end piece inside one cell (at most
      // r sqrt2 / 2). A guarantee for A* + shortcutting, a regression property for Lazy Theta*.
      // Never shorter than the straight line.
      const double d_st = planner.distances_from(from)[geo.linear(ct)];
      const double exit_m = start_in_block ? ((*path)[1] - from).norm() : 0.0;
      const double length = path_length_m(*path);
      EXPECT_LE(length, exit_m + d_st + kSqrt2 * geo.resolution_m + kRound);
      EXPECT_GE(length, (to - from).norm() - kRound);
    }
  }
  EXPECT_GT(planned, 1000);
  EXPECT_GT(refused, 50);
}

TEST(GridPlanner, DistancesEqualBellmanFordExactly) {
  for (std::uint64_t seed = 1; seed <= 150; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    const TestGrid g = random_grid(rng, 14, 11);
    const GridGeometry& geo = g.map.geometry;
    const GridPlanner planner(g.map);
    std::uniform_int_distribution<int> ux(0, geo.width - 1), uy(0, geo.height - 1);
    const CellIndex c{ux(rng), uy(rng)};
    const Vec2 source = point_in(g, c, rng);
    const auto free_mask = free_cells(g);
    if (std::none_of(free_mask.begin(), free_mask.end(), [](bool f) { return f; })) continue;
    const CellIndex s = g.blocked(c.x, c.y) ? brute_nearest(g, source, free_mask).cell : c;
    const auto expected = bellman_ford(g, s.x, s.y);
    const auto got = planner.distances_from(source);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i], expected[i]) << "seed " << seed << " cell " << i;
  }
}

// A wavefront stopped at max_m is exact up to it and +inf beyond (Dijkstra finalises cells in
// distance order, so stopping when the next one is farther loses nothing nearer).
TEST(GridPlanner, ABoundedWavefrontIsExactWithinItsBoundAndInfiniteBeyond) {
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(3000 + seed);
    const TestGrid g = random_grid(rng, 14, 11);
    const GridPlanner planner(g.map);
    const Vec2 source = g.map.geometry.origin_m + Vec2(0.31, 0.27) * g.map.geometry.resolution_m * 10;
    const auto full = planner.distances_from(source);
    const double max_m = 4.0 * g.map.geometry.resolution_m;
    const auto bounded = planner.distances_from(source, max_m);
    int inside = 0;
    for (std::size_t i = 0; i < full.size(); ++i) {
      if (full[i] <= max_m) {
        EXPECT_EQ(bounded[i], full[i]) << "seed " << seed << " cell " << i;
        ++inside;
      } else {
        EXPECT_EQ(bounded[i], kInf) << "seed " << seed << " cell " << i;
      }
    }
    if (std::any_of(full.begin(), full.end(), [](double d) { return d == 0.0; })) {
      EXPECT_GT(inside, 0);
    }
  }
}

TEST(GridPlanner, NearestReachableIsTheNearestFreeCellOfTheSameComponent) {
  int projected = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(5000 + seed);
    const TestGrid g = random_grid(rng, 30, 24);
    const GridGeometry& geo = g.map.geometry;
    const GridPlanner planner(g.map);
    std::uniform_int_distribution<int> ux(0, geo.width - 1), uy(0, geo.height - 1);
    std::uniform_real_distribution<double> margin(-3.0, 3.0);
    for (int k = 0; k < 10; ++k) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " k " << k);
      CellIndex cf{ux(rng), uy(rng)};
      for (int tries = 0; g.blocked(cf.x, cf.y) && tries < 1000; ++tries) cf = {ux(rng), uy(rng)};
      if (g.blocked(cf.x, cf.y)) continue;
      const Vec2 from = point_in(g, cf, rng);
      // Probe points in blocked cells, free cells and a band around the grid.
      const Vec2 p =
          point_in(g, {ux(rng), uy(rng)}, rng) + (k % 4 == 3 ? Vec2(margin(rng), margin(rng)) : Vec2::Zero());
      const auto reach = bfs_reach(g, cf.x, cf.y);
      const auto got = planner.nearest_reachable(p, from);
      ASSERT_TRUE(got);
      const CellIndex pc = geo.cell_of(p);
      if (geo.contains(pc) && reach[geo.linear(pc)]) {
        EXPECT_EQ(*got, p);
        continue;
      }
      ++projected;
      const Nearest best = brute_nearest(g, p, reach);
      const CellIndex gc = geo.cell_of(*got);
      ASSERT_TRUE(geo.contains(gc));
      EXPECT_TRUE(reach[geo.linear(gc)]) << "projected into another component";
      EXPECT_NEAR((*got - geo.centre_of(gc)).norm(), 0.0, kRound);
      EXPECT_NEAR((*got - p).norm(), best.d_m, kRound);
      if (best.second_m - best.d_m > kRound) {
        EXPECT_EQ(gc, best.cell);
      }
      // A projected target is plannable from `from`.
      EXPECT_TRUE(planner.plan(from, *got).has_value());
    }
  }
  EXPECT_GT(projected, 500);
}

// ---- separated rooms, blocked ends ----

TEST(GridPlanner, SeparatedRoomsAreUnreachable) {
  TestGrid g(20, 10, 0.1);
  g.block(10, 0, 10, 9);
  const GridPlanner planner(g.map);
  const Vec2 left = g.at(2.5, 5.5), right = g.at(17.5, 5.5);
  EXPECT_FALSE(planner.plan(left, right));
  EXPECT_FALSE(planner.reachable(left, right));
  EXPECT_FALSE(planner.geodesic_to_disc_m(left, right, 0.5));
  const auto d = planner.distances_from(left);
  EXPECT_EQ(d[g.map.geometry.linear({17, 5})], kInf);
  EXPECT_EQ(d[g.map.geometry.linear({10, 5})], kInf);
  EXPECT_NEAR(d[g.map.geometry.linear({5, 5})], 0.3, kRound);
  // The nearest reachable cell to a point in the right room lies on the left of the wall.
  const auto proj = planner.nearest_reachable(g.at(11.2, 5.5), left);
  ASSERT_TRUE(proj);
  EXPECT_NEAR((*proj - g.at(9.5, 5.5)).norm(), 0.0, kRound);
  // ... and the geodesic into a disc that spans the wall reaches it on the left side.
  const auto geo = planner.geodesic_to_disc_m(left, g.at(10.5, 5.5), 0.3);
  ASSERT_TRUE(geo);
  EXPECT_NEAR(*geo, (g.at(10.5, 5.5) - left).norm() - 0.3, kRound);
}

TEST(GridPlanner, BlockedGoalIsRefusedBlockedStartLeavesFirst) {
  TestGrid g(30, 20, 0.1);
  g.block(10, 5, 14, 14);
  const GridPlanner planner(g.map);
  EXPECT_FALSE(planner.plan(g.at(2.5, 2.5), g.at(12.3, 9.1)));        // goal in the block
  EXPECT_FALSE(planner.plan(g.at(2.5, 2.5), g.at(31.0, 2.5)));        // goal outside the grid
  EXPECT_FALSE(planner.plan(g.at(2.5, 2.5), Vec2(std::nan(""), 0)));  // not finite
  EXPECT_FALSE(planner.is_free(g.at(12.3, 9.1)));
  EXPECT_FALSE(planner.is_free(g.at(-0.5, 3.0)));
  EXPECT_TRUE(planner.is_free(g.at(2.5, 2.5)));

  // From (10.3, 9.2), inside the block: the nearest free centre is (9.5, 9.5) (0.854 cells).
  const Vec2 from = g.at(10.3, 9.2), to = g.at(25.5, 9.5);
  const auto path = planner.plan(from, to);
  ASSERT_TRUE(path);
  expect_clear_path(g, *path, from, to, true);
  EXPECT_NEAR(((*path)[1] - g.at(9.5, 9.5)).norm(), 0.0, kRound);
  EXPECT_TRUE(planner.reachable(from, to));

  // A start outside the grid leaves to the nearest free cell too.
  const auto outside = planner.plan(g.at(-2.0, 3.2), to);
  ASSERT_TRUE(outside);
  EXPECT_NEAR(((*outside)[1] - g.at(0.5, 3.5)).norm(), 0.0, kRound);
}

// ---- construction, copies, threads ----

TEST(GridPlanner, BadInputThrows) {
  TestGrid g(10, 8, 0.1);
  Costmap short_map = g.map;
  short_map.blocked.pop_back();
  EXPECT_THROW(GridPlanner{short_map}, Error);
  Costmap zero_res = g.map;
  zero_res.geometry.resolution_m = 0;
  EXPECT_THROW(GridPlanner{zero_res}, Error);
  Costmap nan_res = g.map;
  nan_res.geometry.resolution_m = std::nan("");
  EXPECT_THROW(GridPlanner{nan_res}, Error);
  Costmap empty = g.map;
  empty.geometry.width = 0;
  empty.blocked.clear();
  EXPECT_THROW(GridPlanner{empty}, Error);
  try {
    GridPlanner{short_map};
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("79"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("80"), std::string::npos) << e.what();
  }
  // All blocked: nothing to plan, nothing reachable, no throw.
  Costmap full = g.map;
  std::fill(full.blocked.begin(), full.blocked.end(), std::uint8_t{1});
  const GridPlanner none(full);
  EXPECT_FALSE(none.plan(g.at(1.5, 1.5), g.at(5.5, 5.5)));
  EXPECT_FALSE(none.nearest_reachable(g.at(1.5, 1.5), g.at(5.5, 5.5)));
  EXPECT_EQ(none.distances_from(g.at(1.5, 1.5))[0], kInf);
}

TEST(GridPlanner, CopiesAndThreadsPlanTheSame) {
  std::mt19937_64 rng(77);
  const TestGrid g = random_grid(rng, 40, 30);
  const GridPlanner planner(g.map);
  std::vector<std::pair<Vec2, Vec2>> queries;
  queries.reserve(200);
  std::uniform_real_distribution<double> ux(0, g.map.geometry.width), uy(0, g.map.geometry.height);
  for (int k = 0; k < 200; ++k) queries.emplace_back(g.at(ux(rng), uy(rng)), g.at(ux(rng), uy(rng)));
  std::vector<std::optional<std::vector<Vec2>>> serial;
  serial.reserve(queries.size());
  for (const auto& [a, b] : queries) serial.push_back(planner.plan(a, b));

  GridPlanner copy = planner;
  for (std::size_t k = 0; k < queries.size(); ++k) EXPECT_EQ(copy.plan(queries[k].first, queries[k].second), serial[k]);

  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (std::size_t k = 0; k < queries.size(); ++k)
          if (planner.plan(queries[k].first, queries[k].second) != serial[k]) ++mismatches[t];
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace rftaxis::world
