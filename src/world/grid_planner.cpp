#include "rftaxis/world/grid_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <string>
#include <utility>

#include "rftaxis/core/error.hpp"

namespace rftaxis::world {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt2 = std::numbers::sqrt2;

// The 8 moves, orthogonal first (a fixed order is part of the deterministic tie-breaking).
constexpr std::array<int, 8> kDx = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr std::array<int, 8> kDy = {0, 1, 0, -1, 1, 1, -1, -1};

bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

/// Octile length [m] of n_orth orthogonal and n_diag diagonal moves, one correctly rounded fma so the
/// value does not depend on the compiler's contraction choices.
double octile_m(double resolution_m, std::int32_t n_orth, std::int32_t n_diag) {
  return resolution_m * std::fma(static_cast<double>(n_diag), kSqrt2, static_cast<double>(n_orth));
}

struct HeapEntry {
  double f;  // priority (A*: g + h; Dijkstra: g)
  double g;
  std::int32_t id;
};
// std::*_heap keeps the "largest" on top: an entry is "less" when it should come out later.
// Lowest f first; among equal f the larger g (deeper, closer to the goal); then the lower cell index.
struct ComesLater {  // a function object, so the heap algorithms inline it
  bool operator()(const HeapEntry& a, const HeapEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.id > b.id;
  }
};
constexpr ComesLater kComesLater{};

}  // namespace

// ---- search buffers: one per concurrent call, reused across calls ----

struct GridPlanner::Scratch {
  explicit Scratch(std::size_t n) : g(n, kInf), parent(n, -1), stamp(n, 0) { heap.reserve(1024); }
  std::vector<double> g;             // path cost [cells], valid when stamp is this generation's
  std::vector<std::int32_t> parent;  // Theta* parent (any ancestor in line of sight)
  std::vector<std::uint32_t> stamp;  // 2 * gen: open, 2 * gen + 1: closed, else unseen
  std::vector<HeapEntry> heap;
  std::uint32_t gen = 0;

  /// Starts a search: every cell becomes unseen in O(1) (O(n) once every 2^31 searches).
  void begin() {
    heap.clear();
    if (gen >= (std::numeric_limits<std::uint32_t>::max() >> 1) - 1) {
      std::fill(stamp.begin(), stamp.end(), 0U);
      gen = 0;
    }
    ++gen;
  }
  bool seen(std::int32_t i) const { return (stamp[static_cast<std::size_t>(i)] >> 1) == gen; }
  bool closed(std::int32_t i) const { return stamp[static_cast<std::size_t>(i)] == 2 * gen + 1; }
  void open(std::int32_t i, double cost_cells, std::int32_t par) {
    const auto u = static_cast<std::size_t>(i);
    g[u] = cost_cells;
    parent[u] = par;
    stamp[u] = 2 * gen;
  }
  void close(std::int32_t i) { stamp[static_cast<std::size_t>(i)] = 2 * gen + 1; }
};

class GridPlanner::ScratchPool {
 public:
  explicit ScratchPool(std::size_t cells) : cells_(cells) {}
  std::unique_ptr<Scratch> take() {
    {
      std::lock_guard lock(mutex_);
      if (!idle_.empty()) {
        auto s = std::move(idle_.back());
        idle_.pop_back();
        return s;
      }
    }
    return std::make_unique<Scratch>(cells_);
  }
  void give(std::unique_ptr<Scratch> s) {
    std::lock_guard lock(mutex_);
    idle_.push_back(std::move(s));
  }

 private:
  std::size_t cells_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Scratch>> idle_;
};

class GridPlanner::ScratchLease {
 public:
  explicit ScratchLease(ScratchPool& pool) : pool_(pool), scratch_(pool.take()) {}
  ~ScratchLease() { pool_.give(std::move(scratch_)); }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  Scratch& operator*() { return *scratch_; }

 private:
  ScratchPool& pool_;
  std::unique_ptr<Scratch> scratch_;
};

// ---- construction ----

GridPlanner::GridPlanner(Costmap costmap) : costmap_(std::move(costmap)) {
  const GridGeometry& geo = costmap_.geometry;
  if (!(std::isfinite(geo.resolution_m) && geo.resolution_m > 0)) {
    throw Error("world.costmap.resolution_m: must be finite and > 0, got " + std::to_string(geo.resolution_m));
  }
  if (!finite(geo.origin_m)) throw Error("world.costmap.origin_m: must be finite");
  if (geo.width <= 0 || geo.height <= 0) {
    throw Error("world.costmap: grid must have cells, got " + std::to_string(geo.width) + " x " +
                std::to_string(geo.height));
  }
  // Padded cell ids and the octile move counts are int32.
  if (static_cast<double>(geo.width + 2.0) * (geo.height + 2.0) > std::numeric_limits<std::int32_t>::max() / 4.0) {
    throw Error("world.costmap: grid too large, " + std::to_string(geo.width) + " x " + std::to_string(geo.height));
  }
  if (costmap_.blocked.size() != geo.size()) {
    throw Error("world.costmap.blocked: has " + std::to_string(costmap_.blocked.size()) + " cells, the " +
                std::to_string(geo.width) + " x " + std::to_string(geo.height) + " grid needs " +
                std::to_string(geo.size()));
  }
  const std::int32_t w = geo.width, h = geo.height;
  width_ = w;
  stride_ = w + 2;
  const std::int32_t rows = h + 2, np = stride_ * rows;
  const auto up = [](std::int32_t i) { return static_cast<std::size_t>(i); };

  pblocked_.assign(up(np), 1);
  for (std::int32_t id = 0; id < w * h; ++id) pblocked_[up(pid_of(id))] = costmap_.blocked[up(id)] != 0 ? 1 : 0;

  // Allowed moves: the target free and, for a diagonal, both orthogonal neighbours free.
  std::array<std::int32_t, 8> off{};
  for (std::size_t k = 0; k < 8; ++k) off[k] = kDy[k] * stride_ + kDx[k];
  moves_.assign(up(np), 0);
  for (std::int32_t pid = 0; pid < np; ++pid) {
    if (pblocked_[up(pid)] != 0) continue;
    std::uint8_t bits = 0;
    for (std::size_t k = 0; k < 8; ++k) {
      if (pblocked_[up(pid + off[k])] != 0) continue;
      if (k >= 4 && (pblocked_[up(pid + kDx[k])] != 0 || pblocked_[up(pid + kDy[k] * stride_)] != 0)) continue;
      bits = static_cast<std::uint8_t>(bits | (1U << k));
    }
    moves_[up(pid)] = bits;
  }

  // Summed-area table of blocked cells over the padded grid (Crow 1984): sat_[y * (stride + 1) + x]
  // counts the blocked cells in padded rows < y and columns < x.
  const std::int32_t sat_stride = stride_ + 1;
  sat_.assign(up(sat_stride * (rows + 1)), 0);
  for (std::int32_t y = 0; y < rows; ++y) {
    std::int32_t row_sum = 0;
    for (std::int32_t x = 0; x < stride_; ++x) {
      row_sum += pblocked_[up(y * stride_ + x)];
      sat_[up((y + 1) * sat_stride + x + 1)] = sat_[up(y * sat_stride + x + 1)] + row_sum;
    }
  }

  // 4-connected components of the free cells (the 8-connected graph without corner cutting has the
  // same components), numbered in order of their lowest cell id.
  label_.assign(geo.size(), -1);
  std::vector<std::int32_t> queue;
  queue.reserve(geo.size());
  std::int32_t next_label = 0;
  for (std::int32_t seed = 0; seed < w * h; ++seed) {
    if (costmap_.blocked[up(seed)] != 0 || label_[up(seed)] >= 0) continue;
    queue.clear();
    queue.push_back(pid_of(seed));
    label_[up(seed)] = next_label;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::int32_t pid = queue[head];
      for (std::size_t k = 0; k < 4; ++k) {
        if ((moves_[up(pid)] & (1U << k)) == 0) continue;
        const std::int32_t n = pid + off[k];
        std::int32_t& l = label_[up(id_of(n))];
        if (l >= 0) continue;
        l = next_label;
        queue.push_back(n);
      }
    }
    ++next_label;
  }
  pool_ = std::make_unique<ScratchPool>(up(np));
}

GridPlanner::GridPlanner(const GridPlanner& other)
    : costmap_(other.costmap_),
      width_(other.width_),
      stride_(other.stride_),
      label_(other.label_),
      pblocked_(other.pblocked_),
      moves_(other.moves_),
      sat_(other.sat_),
      pool_(std::make_unique<ScratchPool>(other.pblocked_.size())) {}
GridPlanner& GridPlanner::operator=(const GridPlanner& other) {
  if (this != &other) *this = GridPlanner(other);
  return *this;
}
GridPlanner::GridPlanner(GridPlanner&&) noexcept = default;
GridPlanner& GridPlanner::operator=(GridPlanner&&) noexcept = default;
GridPlanner::~GridPlanner() = default;

// ---- cells ----

std::optional<std::int32_t> GridPlanner::cell_id(const Vec2& p) const {
  const GridGeometry& geo = costmap_.geometry;
  const Vec2 u = (p - geo.origin_m) / geo.resolution_m;  // as GridGeometry::cell_of
  if (!(u.x() >= 0 && u.y() >= 0 && u.x() < geo.width && u.y() < geo.height)) return std::nullopt;
  const auto x = static_cast<std::int32_t>(std::floor(u.x())), y = static_cast<std::int32_t>(std::floor(u.y()));
  return y * geo.width + x;
}

bool GridPlanner::is_free(const Vec2& p) const {
  const auto id = cell_id(p);
  return id && costmap_.blocked[static_cast<std::size_t>(*id)] == 0;
}

// Ring search outward from p's (clamped) cell. A cell on Chebyshev ring k has its centre at least
// k - 1/2 cells from p (p lies in, or beyond the clamped side of, the ring's centre cell), so the
// search stops once (k - 1/2)^2 exceeds the best squared distance found.
std::optional<std::int32_t> GridPlanner::nearest_cell(const Vec2& p, std::int32_t label) const {
  const GridGeometry& geo = costmap_.geometry;
  const std::int32_t w = geo.width, h = geo.height;
  const Vec2 u = (p - geo.origin_m) / geo.resolution_m;
  const auto cx = static_cast<std::int32_t>(std::clamp(std::floor(u.x()), 0.0, static_cast<double>(w - 1)));
  const auto cy = static_cast<std::int32_t>(std::clamp(std::floor(u.y()), 0.0, static_cast<double>(h - 1)));
  const std::int32_t kmax = std::max({cx, w - 1 - cx, cy, h - 1 - cy});
  double best_sq = kInf;
  std::int32_t best = -1;
  const auto consider = [&](std::int32_t x, std::int32_t y) {
    const std::int32_t id = y * w + x;
    const std::int32_t l = label_[static_cast<std::size_t>(id)];
    if (l < 0 || (label >= 0 && l != label)) return;
    const double dx = x + 0.5 - u.x(), dy = y + 0.5 - u.y();
    const double d_sq = dx * dx + dy * dy;
    if (best < 0 || d_sq < best_sq || (d_sq == best_sq && id < best)) {
      best_sq = d_sq;
      best = id;
    }
  };
  for (std::int32_t k = 0; k <= kmax; ++k) {
    const double bound = k - 0.5;
    if (best >= 0 && k > 0 && bound * bound > best_sq) break;
    const std::int32_t y0 = std::max(0, cy - k), y1 = std::min(h - 1, cy + k);
    const std::int32_t x0 = std::max(0, cx - k), x1 = std::min(w - 1, cx + k);
    for (std::int32_t y = y0; y <= y1; ++y) {
      if (y == cy - k || y == cy + k) {
        for (std::int32_t x = x0; x <= x1; ++x) consider(x, y);
      } else {
        if (cx - k >= 0) consider(cx - k, y);
        if (cx + k < w && k > 0) consider(cx + k, y);
      }
    }
  }
  if (best < 0) return std::nullopt;
  return best;
}

std::optional<std::int32_t> GridPlanner::start_cell(const Vec2& p) const {
  if (!finite(p)) return std::nullopt;
  const auto id = cell_id(p);
  if (id && label_[static_cast<std::size_t>(*id)] >= 0) return id;
  return nearest_cell(p, -1);
}

bool GridPlanner::reachable(const Vec2& a, const Vec2& b) const {
  const auto sa = start_cell(a), sb = start_cell(b);
  return sa && sb && label_[static_cast<std::size_t>(*sa)] == label_[static_cast<std::size_t>(*sb)];
}

// ---- line of sight ----

namespace {

int ifloor(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i ? 1 : 0);
}
int iceil(double v) {
  const int i = static_cast<int>(v);
  return i + (v > i ? 1 : 0);
}

// Closed supercover along the major axis u (x, or y when kSteep), minor axis v, |dv/du| <= 1: for
// each column c whose closed range [c, c + 1] meets the segment's u-range, the rows whose closed
// range meets the segment's v-range over that column. A segment through a lattice point therefore
// tests all four cells around it and one along a grid line both sides: a path never touches a
// blocked cell. Each column's v-range is computed from the end points (no accumulated rounding).
template <bool kSteep>
bool sweep(const std::uint8_t* blocked, std::int32_t stride, double u0, double v0, double u1, double v1) {
  const auto at = [stride](int c, int r) {
    return static_cast<std::size_t>(kSteep ? (c + 1) * stride + (r + 1) : (r + 1) * stride + (c + 1));
  };
  if (u1 < u0) {
    std::swap(u0, u1);
    std::swap(v0, v1);
  }
  const double slope = u1 > u0 ? (v1 - v0) / (u1 - u0) : 0.0;
  const int c_last = ifloor(u1);
  for (int c = iceil(u0) - 1; c <= c_last; ++c) {
    const double ua = std::max(static_cast<double>(c), u0), ub = std::min(static_cast<double>(c + 1), u1);
    const double va = ua == u0 ? v0 : v0 + (ua - u0) * slope;
    const double vb = ub == u1 ? v1 : v0 + (ub - u0) * slope;
    const int r_lo = iceil(std::min(va, vb)) - 1, r_hi = ifloor(std::max(va, vb));
    for (int r = r_lo; r <= r_hi; ++r) {
      if (blocked[at(c, r)] != 0) return false;
    }
  }
  return true;
}

}  // namespace

// Every cell the segment touches lies in the box of cells [ceil(min) - 1, floor(max)] on each axis.
// A box without blocked cells (summed-area table, O(1)) clears the whole segment; otherwise halve
// the segment (the touched cells of the halves are those of the whole) until the box is small,
// then sweep it exactly. Long segments through open rooms or along corridors cost O(1), one that
// grazes obstacles O(log length) boxes per grazing.
bool GridPlanner::line_of_sight(const Vec2& a, const Vec2& b) const {
  const double w = width_, h = costmap_.geometry.height;
  const auto inside = [&](const Vec2& p) { return p.x() >= 0 && p.y() >= 0 && p.x() <= w && p.y() <= h; };
  if (!inside(a) || !inside(b)) return false;  // also rejects NaN
  return clear_segment(a, b);
}

bool GridPlanner::clear_segment(const Vec2& a, const Vec2& b) const {
  // Padded cell box.
  const int x0 = iceil(std::min(a.x(), b.x())), x1 = ifloor(std::max(a.x(), b.x())) + 1;
  const int y0 = iceil(std::min(a.y(), b.y())), y1 = ifloor(std::max(a.y(), b.y())) + 1;
  const std::int32_t ss = stride_ + 1;
  const auto s = [&](int x, int y) {
    return sat_[static_cast<std::size_t>(y) * static_cast<std::size_t>(ss) + static_cast<std::size_t>(x)];
  };
  if (s(x1 + 1, y1 + 1) - s(x0, y1 + 1) - s(x1 + 1, y0) + s(x0, y0) == 0) return true;
  if (x1 - x0 <= 4 && y1 - y0 <= 4) {
    if (std::abs(b.x() - a.x()) >= std::abs(b.y() - a.y())) {
      return sweep<false>(pblocked_.data(), stride_, a.x(), a.y(), b.x(), b.y());
    }
    return sweep<true>(pblocked_.data(), stride_, a.y(), a.x(), b.y(), b.x());
  }
  const Vec2 m = 0.5 * (a + b);
  return clear_segment(a, m) && clear_segment(m, b);
}

// ---- Lazy Theta* ----

// Returns the waypoints in cell units, start_cells .. goal_cells (ids as linear()). start and goal
// are connected (same label), so the search always reaches the goal.
std::vector<Vec2> GridPlanner::search(std::int32_t start_id, const Vec2& start_cells, std::int32_t goal_id,
                                      const Vec2& goal_cells, Scratch& s) const {
  const std::int32_t start = pid_of(start_id), goal = pid_of(goal_id), stride = stride_;
  std::array<std::int32_t, 8> off{};
  for (std::size_t k = 0; k < 8; ++k) off[k] = kDy[k] * stride + kDx[k];
  // Cell centre of a padded id (the padding shifts by one cell).
  const auto pos = [&](std::int32_t pid) -> Vec2 {
    if (pid == start) return start_cells;
    if (pid == goal) return goal_cells;
    const std::int32_t row = pid / stride, col = pid % stride;
    return {col - 0.5, row - 0.5};
  };
  const auto u = [](std::int32_t i) { return static_cast<std::size_t>(i); };

  s.begin();
  s.open(start, 0.0, start);
  s.heap.push_back({(start_cells - goal_cells).norm(), 0.0, start});
  while (!s.heap.empty()) {
    std::pop_heap(s.heap.begin(), s.heap.end(), kComesLater);
    const HeapEntry top = s.heap.back();
    s.heap.pop_back();
    const std::int32_t id = top.id;
    if (s.closed(id) || top.g != s.g[u(id)]) continue;  // stale entry
    const Vec2 p_id = pos(id);
    const std::int32_t row = id / stride, col = id % stride;
    const Vec2 centre(col - 0.5, row - 0.5);
    // Neighbour k's position: its centre, or the exact start / goal point.
    const auto pos_k = [&](std::size_t k, std::int32_t n) -> Vec2 {
      if (n == goal) return goal_cells;
      if (n == start) return start_cells;
      return centre + Vec2(kDx[k], kDy[k]);
    };
    const unsigned moves = moves_[u(id)];

    // Lazy Theta* SetVertex: the parent was assumed visible when id was relaxed; if it is not, take
    // the best already expanded neighbour instead (a grid move, always free).
    if (const std::int32_t par = s.parent[u(id)]; par != id && !line_of_sight(pos(par), p_id)) {
      double best = kInf;
      std::int32_t best_par = -1;
      for (std::size_t k = 0; k < 8; ++k) {
        const std::int32_t n = id + off[k];
        if ((moves & (1U << k)) == 0 || !s.closed(n)) continue;
        const double cand = s.g[u(n)] + (pos_k(k, n) - p_id).norm();
        if (cand < best) {
          best = cand;
          best_par = n;
        }
      }
      if (best_par >= 0) {  // always: id was relaxed from an expanded neighbour
        s.g[u(id)] = best;
        s.parent[u(id)] = best_par;
      }
    }
    s.close(id);
    if (id == goal) break;

    const std::int32_t par = s.parent[u(id)];
    const Vec2 p_par = pos(par);
    const double g_par = s.g[u(par)];
    for (std::size_t k = 0; k < 8; ++k) {
      const std::int32_t n = id + off[k];
      if ((moves & (1U << k)) == 0 || s.closed(n)) continue;
      const Vec2 p_n = pos_k(k, n);
      const double cand = g_par + (p_par - p_n).norm();
      if (!s.seen(n) || cand < s.g[u(n)]) {
        s.open(n, cand, par);
        s.heap.push_back({cand + (p_n - goal_cells).norm(), cand, n});
        std::push_heap(s.heap.begin(), s.heap.end(), kComesLater);
      }
    }
  }

  std::vector<Vec2> path;
  for (std::int32_t id = goal;; id = s.parent[u(id)]) {
    path.push_back(pos(id));
    if (id == start) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// Greedy line-of-sight shortcutting: a waypoint is dropped when the last kept one sees the next.
// Only shortens (triangle inequality). Cell units.
void GridPlanner::shortcut(std::vector<Vec2>& path) const {
  if (path.size() < 3) return;
  std::size_t out = 1, anchor = 0;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    if (line_of_sight(path[anchor], path[i + 1])) continue;
    path[out++] = path[i];
    anchor = i;
  }
  path[out++] = path.back();
  path.resize(out);
}

std::optional<std::vector<Vec2>> GridPlanner::plan(const Vec2& from, const Vec2& to) const {
  if (!finite(from) || !finite(to)) return std::nullopt;
  const auto goal = cell_id(to);
  if (!goal || label_[static_cast<std::size_t>(*goal)] < 0) return std::nullopt;
  const auto start = start_cell(from);
  if (!start || label_[static_cast<std::size_t>(*start)] != label_[static_cast<std::size_t>(*goal)]) {
    return std::nullopt;
  }
  const GridGeometry& geo = costmap_.geometry;
  const auto to_cells = [&](const Vec2& p) -> Vec2 { return (p - geo.origin_m) / geo.resolution_m; };
  const auto centre_cells = [&](std::int32_t id) -> Vec2 {
    const std::int32_t row = id / geo.width, col = id % geo.width;
    return {col + 0.5, row + 0.5};
  };

  const bool exits = cell_id(from) != start;  // from's cell blocked or outside: leave first
  const Vec2 start_cells = exits ? centre_cells(*start) : to_cells(from);
  const Vec2 goal_cells = to_cells(to);

  std::vector<Vec2> cells;  // waypoints in cell units after the exit segment
  if (*start == *goal || line_of_sight(start_cells, goal_cells)) {
    cells = {start_cells, goal_cells};
  } else {
    ScratchLease lease(*pool_);
    cells = search(*start, start_cells, *goal, goal_cells, *lease);
    shortcut(cells);
  }

  std::vector<Vec2> path;
  path.reserve(cells.size() + 1);
  path.push_back(from);
  if (exits) path.push_back(geo.origin_m + geo.resolution_m * cells.front());
  for (std::size_t i = 1; i + 1 < cells.size(); ++i) path.push_back(geo.origin_m + geo.resolution_m * cells[i]);
  if (path.back() == to && path.size() > 1) path.pop_back();  // the exit cell's centre was the goal
  path.push_back(to);
  return path;
}

// ---- Dijkstra wavefront ----

std::vector<double> GridPlanner::distances_from(const Vec2& source, double max_m) const {
  const GridGeometry& geo = costmap_.geometry;
  std::vector<double> dist(geo.size(), kInf);
  const auto start = start_cell(source);
  if (!start) return dist;

  // Move counts (orthogonal, diagonal) of the best sequence found; the key n_orth + n_diag * sqrt(2)
  // orders them exactly (two different count pairs never have equal keys, sqrt(2) being irrational,
  // and their keys differ by far more than rounding for any grid this class accepts).
  const std::size_t np = pblocked_.size();
  const auto u = [](std::int32_t i) { return static_cast<std::size_t>(i); };
  std::array<std::int32_t, 8> off{};
  for (std::size_t k = 0; k < 8; ++k) off[k] = kDy[k] * stride_ + kDx[k];
  std::vector<std::int32_t> n_orth(np, -1), n_diag(np, -1);
  std::vector<std::uint8_t> done(np, 0);
  std::vector<HeapEntry> heap;
  heap.reserve(4096);
  const auto key = [](std::int32_t a, std::int32_t b) { return a + b * kSqrt2; };
  const std::int32_t s = pid_of(*start);
  n_orth[u(s)] = 0;
  n_diag[u(s)] = 0;
  heap.push_back({0.0, 0.0, s});
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), kComesLater);
    const std::int32_t id = heap.back().id;
    if (heap.back().f * geo.resolution_m > max_m) break;  // every cell left is farther
    heap.pop_back();
    if (done[u(id)] != 0) continue;
    done[u(id)] = 1;
    const unsigned moves = moves_[u(id)];
    for (std::size_t k = 0; k < 8; ++k) {
      const std::int32_t n = id + off[k];
      if ((moves & (1U << k)) == 0 || done[u(n)] != 0) continue;
      const bool diagonal = k >= 4;
      const std::int32_t a = n_orth[u(id)] + (diagonal ? 0 : 1), b = n_diag[u(id)] + (diagonal ? 1 : 0);
      const double cand = key(a, b);
      if (n_orth[u(n)] < 0 || cand < key(n_orth[u(n)], n_diag[u(n)])) {
        n_orth[u(n)] = a;
        n_diag[u(n)] = b;
        heap.push_back({cand, 0.0, n});
        std::push_heap(heap.begin(), heap.end(), kComesLater);
      }
    }
  }
  for (std::int32_t id = 0; id < static_cast<std::int32_t>(geo.size()); ++id) {
    const std::int32_t p = pid_of(id);
    if (done[u(p)] != 0) dist[u(id)] = octile_m(geo.resolution_m, n_orth[u(p)], n_diag[u(p)]);
  }
  return dist;
}

// ---- projection and scoring ----

std::optional<Vec2> GridPlanner::nearest_reachable(const Vec2& p, const Vec2& from) const {
  if (!finite(p)) return std::nullopt;
  const auto start = start_cell(from);
  if (!start) return std::nullopt;
  const std::int32_t label = label_[static_cast<std::size_t>(*start)];
  if (const auto own = cell_id(p); own && label_[static_cast<std::size_t>(*own)] == label) return p;
  const auto best = nearest_cell(p, label);
  if (!best) return std::nullopt;
  const GridGeometry& geo = costmap_.geometry;
  return geo.centre_of({*best % geo.width, *best / geo.width});
}

std::optional<double> GridPlanner::geodesic_to_disc_m(const Vec2& from, const Vec2& goal, double radius_m) const {
  if (!finite(from) || !finite(goal) || !(radius_m >= 0)) return std::nullopt;
  if ((from - goal).norm() <= radius_m) return 0.0;
  const auto target = nearest_reachable(goal, from);
  if (!target) return std::nullopt;
  const auto path = plan(from, *target);
  if (!path) return std::nullopt;
  double length_m = 0;
  for (std::size_t i = 0; i + 1 < path->size(); ++i) {
    const Vec2 p = (*path)[i], d = (*path)[i + 1] - p, q = p - goal;
    // First t in [0, 1] with |q + t d| = r, p being outside the disc: the smaller root of
    // |d|^2 t^2 + 2 (d.q) t + |q|^2 - r^2 = 0.
    const double a = d.squaredNorm(), b = d.dot(q), c = q.squaredNorm() - radius_m * radius_m;
    const double disc = b * b - a * c;
    if (a > 0 && disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t >= 0 && t <= 1) return length_m + t * std::sqrt(a);
    }
    length_m += std::sqrt(a);
  }
  return std::nullopt;
}

double path_length_m(std::span<const Vec2> path) {
  double length_m = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length_m += (path[i] - path[i - 1]).norm();
  return length_m;
}

}  // namespace rftaxis::world
