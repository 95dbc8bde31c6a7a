// Field rate of a scenario's world (Google Benchmark): Channel::received_dbm for every node at
// every point of a list, one core; items_per_second = points per second. The baseline that the
// Python binding's Field.received_dbm is measured against in the same run
// (bench/python_field_bench.py; docs/python.md, "Throughput").
//
//   rftaxis_bench_scenario_field [--scenario=FILE] [--episode=K] [--points=FILE] [benchmark flags]
// --points: raw little-endian float64 x,y,z triples (numpy's tofile); default 1e6 points uniform
// over world.bounds (Rng seed 1). Default scenario: the built-in office.
#include <benchmark/benchmark.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "rftaxis/core/error.hpp"
#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"

namespace {

using rftaxis::Vec3;

std::vector<Vec3> read_points(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw rftaxis::Error("cannot open points file " + file);
  std::vector<double> v;
  double x;
  while (in.read(reinterpret_cast<char*>(&x), sizeof x)) v.push_back(x);
  if (v.size() % 3 != 0 || v.empty()) throw rftaxis::Error(file + ": expected x,y,z float64 triples");
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < v.size(); i += 3) pts.emplace_back(v[i], v[i + 1], v[i + 2]);
  return pts;
}

std::vector<Vec3> uniform_points(const rftaxis::experiment::Scenario& s, std::size_t n) {
  rftaxis::Rng rng(1);
  const auto& w = s.world;
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < n; ++i)
    pts.emplace_back(rng.uniform(w.bounds_min.x(), w.bounds_max.x()), rng.uniform(w.bounds_min.y(), w.bounds_max.y()),
                     w.dimensions == 3 ? rng.uniform(w.bounds_min.z(), w.bounds_max.z()) : 0.0);
  return pts;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_file, points_file;
  std::uint64_t episode = 0;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--scenario=", 0) == 0) {
      scenario_file = a.substr(11);
    } else if (a.rfind("--points=", 0) == 0) {
      points_file = a.substr(9);
    } else if (a.rfind("--episode=", 0) == 0) {
      episode = std::stoull(a.substr(10));
    } else {
      rest.push_back(argv[i]);
    }
  }
  try {
    const auto s = scenario_file.empty() ? rftaxis::experiment::default_scenario()
                                         : rftaxis::experiment::load_scenario(scenario_file);
    const auto channel = rftaxis::experiment::episode_channel(s, s.seed, episode);
    const auto points = points_file.empty() ? uniform_points(s, 1'000'000) : read_points(points_file);
    const int dims = s.world.dimensions;
    benchmark::RegisterBenchmark("BM_ScenarioReceived", [&](benchmark::State& state) {
      const std::size_t nodes = channel.node_count();
      std::vector<double> out(points.size() * nodes);
      for (auto _ : state) {
        for (std::size_t i = 0; i < points.size(); ++i) {
          const Vec3 x(points[i].x(), points[i].y(), dims == 3 ? points[i].z() : 0.0);
          for (std::size_t k = 0; k < nodes; ++k) out[i * nodes + k] = channel.received_dbm(k, x);
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
      }
      state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * points.size()));
      state.counters["nodes"] = static_cast<double>(nodes);
    })->Unit(benchmark::kMillisecond);
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
