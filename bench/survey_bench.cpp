// The measured flat as the field (radio.survey) against the synthetic field of the same scenario
// (Google Benchmark; docs/calibrate.md, "Speed"):
//  - BM_FlatEpisode/<field>/<algorithm>: whole taxis episodes seeking anchor1 in the Kolakowski flat
//    (bench/flat/anchor1.yaml) on the survey field, and on its synthetic twin
//    (examples/kolakowski_flat_synthetic.yaml: the calibrated pooled law, shadowing and noise of
//    `rftaxis calibrate`, the same map, robot and taxis); counter episodes_per_s (one core). The
//    floor plan is built once per benchmark (as Monte Carlo does).
//  - BM_FieldEval/<field>: one mean_dbm evaluation at random points of the flat.
//  - BM_SurveyLoad: loading the survey scenario (read, fit, krige the six anchors onto the grid).
// Read rates as ratios within one run; the machine varies between runs.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"

namespace rftaxis::experiment {
namespace {

std::filesystem::path root() { return std::filesystem::path(RFTAXIS_SOURCE_DIR); }

Scenario flat(bool survey, const std::string& algorithm, const std::string& estimator = "linear_fit") {
  const auto file = survey ? root() / "bench/flat/anchor1.yaml" : root() / "examples/kolakowski_flat_synthetic.yaml";
  return load_scenario(file, {{"taxis.algorithm", algorithm}, {"taxis.estimator", estimator}, {"objective.seek", "anchor1"}});
}

void run_episodes(benchmark::State& state, const Scenario& s) {
  const auto floor = make_floor(s);
  std::uint64_t index = 0;
  for (auto _ : state) {
    const EpisodeResult r = run_scenario_episode(s, s.seed, index++ % 64, nullptr, floor.get());
    benchmark::DoNotOptimize(r.final_error_m);
  }
  state.counters["episodes_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_FlatEpisode_Survey_Fdsa(benchmark::State& state) { run_episodes(state, flat(true, "fdsa")); }
void BM_FlatEpisode_Synthetic_Fdsa(benchmark::State& state) { run_episodes(state, flat(false, "fdsa")); }
void BM_FlatEpisode_Survey_Spsa(benchmark::State& state) { run_episodes(state, flat(true, "spsa")); }
void BM_FlatEpisode_Synthetic_Spsa(benchmark::State& state) { run_episodes(state, flat(false, "spsa")); }
void BM_FlatEpisode_Survey_Chemotaxis(benchmark::State& state) { run_episodes(state, flat(true, "chemotaxis")); }
void BM_FlatEpisode_Synthetic_Chemotaxis(benchmark::State& state) { run_episodes(state, flat(false, "chemotaxis")); }
void BM_FlatEpisode_Survey_Continuous(benchmark::State& state) { run_episodes(state, flat(true, "continuous")); }
void BM_FlatEpisode_Synthetic_Continuous(benchmark::State& state) { run_episodes(state, flat(false, "continuous")); }
BENCHMARK(BM_FlatEpisode_Survey_Fdsa)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Synthetic_Fdsa)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Survey_Spsa)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Synthetic_Spsa)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Survey_Chemotaxis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Synthetic_Chemotaxis)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Survey_Continuous)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FlatEpisode_Synthetic_Continuous)->Unit(benchmark::kMillisecond);

void field_eval(benchmark::State& state, bool survey) {
  const Scenario s = flat(survey, "fdsa");
  const auto channel = episode_channel(s, s.seed, 0);
  Rng rng(1);
  std::vector<Vec3> points;
  for (int i = 0; i < 4096; ++i) points.emplace_back(rng.uniform(0, 9), rng.uniform(0, 7), 0.0);
  std::size_t i = 0;
  double sink = 0;
  for (auto _ : state) sink += channel.mean_dbm(0, points[i++ & 4095]);
  benchmark::DoNotOptimize(sink);
}
void BM_FieldEval_Survey(benchmark::State& state) { field_eval(state, true); }
void BM_FieldEval_Synthetic(benchmark::State& state) { field_eval(state, false); }
BENCHMARK(BM_FieldEval_Survey);
BENCHMARK(BM_FieldEval_Synthetic);

void BM_SurveyLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(flat(true, "fdsa").survey_nodes.size());
}
BENCHMARK(BM_SurveyLoad)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace rftaxis::experiment
