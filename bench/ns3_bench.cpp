// rftaxis against ns-3 3.37 (libns3-dev), in one process and one run, one core.
//
// ns-3: PropagationLossModel::CalcRxPower(txPowerDbm, a, b) with two ConstantPositionMobilityModel
// objects; node B is moved before every call (SetPosition, as a mobility model does for a moving
// robot) along the same robot legs as ours. Models: LogDistancePropagationLossModel alone, and
// LogDistance chained (SetNext) with NakagamiPropagationLossModel, m = 1 (Rayleigh) in every
// distance band -- a fresh Erlang(1) draw per call, i.e. fading that is *not* frozen in space.
// Ours: path loss only (Channel::mean_dbm), and path loss + 10 walls + 24-wave frozen multipath
// point by point (Channel::received_dbm), as the simulated robot evaluates them.
// Rates are samples per second (items_per_second); after the table, each of ours is printed as a
// ratio to ns-3's LogDistance and to LogDistance + Nakagami, from the medians of this run.
//
// Build: apt-get install libns3-dev, reconfigure; the target rftaxis_bench_ns3 appears.
#include <benchmark/benchmark.h>
#include <ns3/constant-position-mobility-model.h>
#include <ns3/double.h>
#include <ns3/propagation-loss-model.h>
#include <ns3/rng-seed-manager.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "rftaxis/core/rng.hpp"
#include "rftaxis/radio/channel.hpp"
#include "bench_world.hpp"

namespace rftaxis::radio {
namespace {

using namespace bench_world;  // random_floor, robot_legs, Leg, kLegSteps

constexpr double kTxPowerDbm = 20.0;
const Vec3 kNode(20, 30, 0);

// The same log-distance law as ns-3's defaults would be configured to: gamma 3, d0 1 m, L0 40 dB.
ChannelSpec spec_with(int walls, bool fading) {
  ChannelSpec spec;
  spec.path_loss = LogDistancePathLoss{3.0, 1.0, 40.0};
  spec.walls = random_floor(walls, 7);
  if (fading) {
    spec.fading.model = FadingSpec::Model::kMultipath;
    spec.fading.paths = 24;
  }
  spec.nodes = {{"n", kNode, kTxPowerDbm}};
  return spec;
}

ns3::Ptr<ns3::PropagationLossModel> ns3_model(bool nakagami) {
  auto log = ns3::CreateObject<ns3::LogDistancePropagationLossModel>();
  log->SetAttribute("Exponent", ns3::DoubleValue(3.0));
  log->SetAttribute("ReferenceDistance", ns3::DoubleValue(1.0));
  log->SetAttribute("ReferenceLoss", ns3::DoubleValue(40.0));
  if (nakagami) {
    auto nak = ns3::CreateObject<ns3::NakagamiPropagationLossModel>();
    for (const char* m : {"m0", "m1", "m2"}) nak->SetAttribute(m, ns3::DoubleValue(1.0));
    nak->AssignStreams(1);
    log->SetNext(nak);
  }
  return log;
}

void run_ns3(benchmark::State& state, bool nakagami) {
  ns3::RngSeedManager::SetSeed(1);
  const auto model = ns3_model(nakagami);
  auto a = ns3::CreateObject<ns3::ConstantPositionMobilityModel>();
  auto b = ns3::CreateObject<ns3::ConstantPositionMobilityModel>();
  a->SetPosition(ns3::Vector(kNode.x(), kNode.y(), kNode.z()));
  const auto legs = robot_legs(16);
  std::size_t leg = 0;
  double sink = 0;
  for (auto _ : state) {
    const Leg& l = legs[leg++ & 15];
    for (std::size_t i = 0; i < kLegSteps; ++i) {
      const Vec3 x = l.start + static_cast<double>(i) * l.step;
      b->SetPosition(ns3::Vector(x.x(), x.y(), x.z()));
      sink += model->CalcRxPower(kTxPowerDbm, a, b);
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kLegSteps));
}

void run_ours_direct(benchmark::State& state, int walls, bool fading) {
  const auto ch = Channel::realize(spec_with(walls, fading), 1);
  const auto legs = robot_legs(16);
  std::size_t leg = 0;
  double sink = 0;
  for (auto _ : state) {
    const Leg& l = legs[leg++ & 15];
    for (std::size_t i = 0; i < kLegSteps; ++i) {
      const Vec3 x = l.start + static_cast<double>(i) * l.step;
      sink += fading ? ch.received_dbm(0, x) : ch.mean_dbm(0, x);
    }
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kLegSteps));
}

void BM_Ns3LogDistance(benchmark::State& s) { run_ns3(s, false); }
void BM_Ns3LogDistanceNakagami(benchmark::State& s) { run_ns3(s, true); }
void BM_OursPathLoss(benchmark::State& s) { run_ours_direct(s, 0, false); }
void BM_OursWalls10Fading24Direct(benchmark::State& s) { run_ours_direct(s, 10, true); }
BENCHMARK(BM_Ns3LogDistance);
BENCHMARK(BM_Ns3LogDistanceNakagami);
BENCHMARK(BM_OursPathLoss);
BENCHMARK(BM_OursWalls10Fading24Direct);

// Console output as usual, plus the items_per_second of every run (or median aggregate) by name.
class RateReporter : public benchmark::ConsoleReporter {
 public:
  RateReporter() : ConsoleReporter(OO_Tabular) {}  // plain text: the table is meant to be pasted
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const auto it = r.counters.find("items_per_second");
      if (it == r.counters.end()) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Iteration || median) rate[r.run_name.function_name] = it->second.value;
    }
  }
  std::map<std::string, double> rate;
};

}  // namespace
}  // namespace rftaxis::radio

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rftaxis::radio::RateReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& r = reporter.rate;
  const auto get = [&](const char* name) { return r.count(name) ? r.at(name) : 0.0; };
  const double log = get("BM_Ns3LogDistance"), nak = get("BM_Ns3LogDistanceNakagami");
  std::printf("\n%-32s %14s %12s %12s\n", "benchmark", "samples/s", "/ ns3 Log", "/ ns3 Log+Nak");
  for (const auto& [name, rate] : r)
    std::printf("%-32s %14.4g %12.2f %12.2f\n", name.c_str(), rate, log > 0 ? rate / log : 0.0,
                nak > 0 ? rate / nak : 0.0);
  benchmark::Shutdown();
  return 0;
}
