// Field evaluation rates (Google Benchmark). items_per_second = field samples per second, one core.
// Path loss alone; + walls (10 / 100 / 1000, indexed, and brute force for the ratio); + 24-wave
// multipath; + shadowing.
// Read rates as ratios within one run (the machine varies between runs).
#include <benchmark/benchmark.h>

#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/radio/channel.hpp"
#include "bench_world.hpp"

namespace rftaxis::radio {
namespace {

using namespace bench_world;  // random_floor, robot_path

ChannelSpec spec_with(int walls, bool fading, bool shadowing) {
  ChannelSpec spec;
  spec.path_loss = LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = random_floor(walls, 7);
  if (fading) {
    spec.fading.model = FadingSpec::Model::kMultipath;
    spec.fading.paths = 24;
  }
  if (shadowing) spec.shadowing = ShadowingSpec{};
  spec.nodes = {{"n", Vec3(20, 30, 0), 20.0}};
  return spec;
}

void run(benchmark::State& state, const Channel& ch, bool with_fading) {
  const auto path = robot_path(4096);
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) {
    const Vec3& x = path[i++ & 4095];
    sink += with_fading ? ch.received_dbm(0, x) : ch.mean_dbm(0, x);
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

void BM_PathLoss(benchmark::State& state) { run(state, Channel::realize(spec_with(0, false, false), 1), false); }
BENCHMARK(BM_PathLoss);

void BM_PathLossWalls(benchmark::State& state) {
  run(state, Channel::realize(spec_with(static_cast<int>(state.range(0)), false, false), 1), false);
}
BENCHMARK(BM_PathLossWalls)->Arg(10)->Arg(100)->Arg(1000);

void BM_WallsBruteForce(benchmark::State& state) {
  const WallMap map(random_floor(static_cast<int>(state.range(0)), 7));
  const auto path = robot_path(4096);
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) sink += map.loss_db_brute_force(Vec3(20, 30, 0), path[i++ & 4095]);
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_WallsBruteForce)->Arg(10)->Arg(100)->Arg(1000);

void BM_PathLossFading24(benchmark::State& state) { run(state, Channel::realize(spec_with(0, true, false), 1), true); }
BENCHMARK(BM_PathLossFading24);

void BM_PathLoss10WallsFading24(benchmark::State& state) {
  run(state, Channel::realize(spec_with(10, true, false), 1), true);
}
BENCHMARK(BM_PathLoss10WallsFading24);

void BM_FullChannel(benchmark::State& state) {  // + walls 100 + shadowing (256 cosines) + fading
  run(state, Channel::realize(spec_with(100, true, true), 1), true);
}
BENCHMARK(BM_FullChannel);

// --- fading alone: libm reference, vectorised direct, incremental along lines ------------------

MultipathFading fading24() {
  FadingSpec spec;
  spec.model = FadingSpec::Model::kMultipath;
  spec.paths = 24;
  Rng rng(11);
  return MultipathFading::realize(spec, 0.125, 2, Vec3(20, 30, 0), rng);
}

void BM_FadingOnly24Reference(benchmark::State& state) {  // std::sin/std::cos per wave
  const auto f = fading24();
  const auto path = robot_path(4096);
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) sink += std::norm(f.field_reference(path[i++ & 4095]));
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FadingOnly24Reference);

void BM_FadingOnly24Direct(benchmark::State& state) {  // MultipathFading::gain_db (vectorised)
  const auto f = fading24();
  const auto path = robot_path(4096);
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) sink += f.gain_db(path[i++ & 4095]);
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FadingOnly24Direct);

}  // namespace
}  // namespace rftaxis::radio
