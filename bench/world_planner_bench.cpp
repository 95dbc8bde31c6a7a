// Navigation planner cost (Google Benchmark) on the grid a goto-style episode plans over: 30 m x 20 m
// at 0.05 m = 600 x 400 cells. One iteration = one query between random free points of the map.
//   office: 0.1 m walls inflated by 0.25 m (a 0.2 m robot + 0.05 m margin), a corridor and ten
//           rooms with 1 m doors, plus furniture blocks: most queries go round walls.
//   clutter: 25 % of the floor covered by random 0.3-1.5 m blocks (maze-like).
//   open: no obstacles (the line-of-sight shortcut answers).
//   short: office, to a probe point within 1.5 m projected by nearest_reachable (the usual SA move).
// Read times as ratios within one run (the machine varies between runs).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/world/grid_planner.hpp"

namespace rftaxis::world {
namespace {

constexpr double kRes = 0.05;
constexpr int kW = 600, kH = 400;

struct Map {
  Costmap costmap;
  void block_m(double x0, double y0, double x1, double y1, double inflate_m) {
    const auto to_cell = [](double v) { return static_cast<int>(v / kRes); };
    for (int y = std::max(0, to_cell(y0 - inflate_m)); y <= std::min(kH - 1, to_cell(y1 + inflate_m)); ++y)
      for (int x = std::max(0, to_cell(x0 - inflate_m)); x <= std::min(kW - 1, to_cell(x1 + inflate_m)); ++x)
        costmap.blocked[static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x)] = 1;
  }
  void clear_m(double x0, double y0, double x1, double y1) {
    for (int y = static_cast<int>(y0 / kRes); y < static_cast<int>(y1 / kRes); ++y)
      for (int x = static_cast<int>(x0 / kRes); x < static_cast<int>(x1 / kRes); ++x)
        costmap.blocked[static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x)] = 0;
  }
};

Map empty_map() {
  Map m;
  m.costmap.geometry.resolution_m = kRes;
  m.costmap.geometry.width = kW;
  m.costmap.geometry.height = kH;
  m.costmap.blocked.assign(m.costmap.geometry.size(), 0);
  return m;
}

Map office() {
  Map m = empty_map();
  constexpr double kInflate = 0.25, kHalf = 0.05;
  // Corridor y in [9, 11] m; five rooms 6 m wide below and above; doors 1 m wide onto the corridor.
  for (const double y : {9.0, 11.0}) m.block_m(0, y - kHalf, 30, y + kHalf, kInflate);
  for (int k = 1; k < 5; ++k) m.block_m(6.0 * k - kHalf, 0, 6.0 * k + kHalf, 9, kInflate);
  for (int k = 1; k < 5; ++k) m.block_m(6.0 * k - kHalf, 11, 6.0 * k + kHalf, 20, kInflate);
  for (int k = 0; k < 5; ++k) {
    const double door = 6.0 * k + 2.5;
    for (const double y : {9.0, 11.0}) {  // a 1 m door leaves 0.5 m after inflation
      m.clear_m(door + kInflate, y - kHalf - kInflate - kRes, door + 1.0 - kInflate, y + kHalf + kInflate + kRes);
    }
  }
  // Furniture: a desk in each room.
  for (int k = 0; k < 5; ++k) {
    m.block_m(6.0 * k + 1.5, 3.0, 6.0 * k + 4.5, 4.0, kInflate);
    m.block_m(6.0 * k + 1.5, 15.5, 6.0 * k + 4.5, 16.5, kInflate);
  }
  return m;
}

Map clutter() {
  Map m = empty_map();
  Rng rng(11);
  while (true) {
    std::size_t blocked = 0;
    for (const auto b : m.costmap.blocked) blocked += b;
    if (static_cast<double>(blocked) > 0.25 * static_cast<double>(m.costmap.blocked.size())) break;
    const double x = rng.uniform(0, 30), y = rng.uniform(0, 20);
    m.block_m(x, y, x + rng.uniform(0.3, 1.5), y + rng.uniform(0.3, 1.5), 0.0);
  }
  return m;
}

/// Query pairs between free points: across the whole map, or (short) a probe point within 1.5 m,
/// projected as an episode does, the typical SA move.
std::vector<std::pair<Vec2, Vec2>> queries(const GridPlanner& planner, bool short_moves) {
  Rng rng(5);
  const auto free_point = [&] {
    while (true) {
      Vec2 p(rng.uniform(0, 30), rng.uniform(0, 20));
      if (planner.is_free(p)) return p;
    }
  };
  std::vector<std::pair<Vec2, Vec2>> q;
  while (q.size() < 512) {
    const Vec2 a = free_point();
    if (!short_moves) {
      q.emplace_back(a, free_point());
      continue;
    }
    const Vec2 probe = a + Vec2(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5));
    if (const auto b = planner.nearest_reachable(probe, a)) q.emplace_back(a, *b);
  }
  return q;
}

template <typename Query>
void run(benchmark::State& state, const Map& map, Query query, bool short_moves = false) {
  const GridPlanner planner(map.costmap);
  const auto q = queries(planner, short_moves);
  std::size_t i = 0, found = 0;
  for (auto _ : state) {
    const auto& [a, b] = q[i++ % q.size()];
    found += query(planner, a, b) ? 1 : 0;
  }
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(i);
}

bool plan_query(const GridPlanner& p, const Vec2& a, const Vec2& b) { return p.plan(a, b).has_value(); }
bool geodesic_query(const GridPlanner& p, const Vec2& a, const Vec2& b) {
  return p.geodesic_to_disc_m(a, b, 1.0).has_value();
}
bool project_query(const GridPlanner& p, const Vec2& a, const Vec2& b) {
  // A probe point 0.5 m beyond b: often inside a wall's inflation.
  return p.nearest_reachable(b + Vec2(0.5, 0.5), a).has_value();
}
bool wavefront_query(const GridPlanner& p, const Vec2& a, const Vec2& /*b*/) { return !p.distances_from(a).empty(); }

void BM_PlanOffice(benchmark::State& s) { run(s, office(), plan_query); }
void BM_PlanClutter(benchmark::State& s) { run(s, clutter(), plan_query); }
void BM_PlanOpen(benchmark::State& s) { run(s, empty_map(), plan_query); }
void BM_PlanShortOffice(benchmark::State& s) { run(s, office(), plan_query, true); }
void BM_GeodesicToDiscOffice(benchmark::State& s) { run(s, office(), geodesic_query); }
void BM_NearestReachableOffice(benchmark::State& s) { run(s, office(), project_query); }
void BM_DistancesFromOffice(benchmark::State& s) { run(s, office(), wavefront_query); }
void BM_ConstructOffice(benchmark::State& s) {
  const Map m = office();
  for (auto _ : s) benchmark::DoNotOptimize(GridPlanner(m.costmap));
}
BENCHMARK(BM_PlanOffice)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanClutter)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanOpen)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanShortOffice)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeodesicToDiscOffice)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NearestReachableOffice)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DistancesFromOffice)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ConstructOffice)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rftaxis::world
