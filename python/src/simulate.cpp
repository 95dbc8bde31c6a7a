// rftaxis.simulate and rftaxis.episode: the Monte Carlo runner and one traced episode, with the
// GIL released while they run. The summary is experiment::summary_json, the object
// `rftaxis simulate --json` prints; per-episode columns are those of `simulate --episodes`.
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

#include "bindings.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/summary_json.hpp"

namespace rftaxis::python {
namespace {

using experiment::EpisodeResult;

// One column per field of `simulate --episodes` (apps/rftaxis/simulate_output.cpp), same names.
py::dict episode_columns(const std::vector<EpisodeResult>& r) {
  py::dict d;
  d["episode"] = column<std::uint64_t>(r, [](const EpisodeResult& e) { return e.index; });
  d["seed"] = column<std::uint64_t>(r, [](const EpisodeResult& e) { return e.seed; });
  d["success"] = column<bool>(r, [](const EpisodeResult& e) { return e.success; });
  d["final_error_m"] = column<double>(r, [](const EpisodeResult& e) { return e.final_error_m; });
  d["estimate_error_m"] = column<double>(r, [](const EpisodeResult& e) { return e.estimate_error_m; });
  d["path_length_m"] = column<double>(r, [](const EpisodeResult& e) { return e.path_length_m; });
  d["path_ratio"] = column<double>(r, [](const EpisodeResult& e) { return e.path_ratio(); });
  d["reach_ratio"] = column<double>(r, [](const EpisodeResult& e) { return e.reach_ratio(); });
  d["packets"] = column<std::int64_t>(r, [](const EpisodeResult& e) { return e.packets; });
  d["time_s"] = column<double>(r, [](const EpisodeResult& e) { return e.time_s; });
  d["iterations"] = column<std::int32_t>(r, [](const EpisodeResult& e) { return e.iterations; });
  d["holds"] = column<std::int32_t>(r, [](const EpisodeResult& e) { return e.holds; });
  d["arrived"] = column<bool>(r, [](const EpisodeResult& e) { return e.arrived; });
  d["uncertainty_m"] = column<double>(r, [](const EpisodeResult& e) { return e.uncertainty_m; });
  d["rejected_peaks"] = column<std::int32_t>(r, [](const EpisodeResult& e) { return e.rejected_peaks; });
  d["ascent_reaches"] = column<bool>(r, [](const EpisodeResult& e) { return e.ascent_reaches; });
  d["ascent_reach_ratio"] = column<double>(r, [](const EpisodeResult& e) { return e.ascent_reach_ratio(); });
  d["noticed_reach_ratio"] = column<double>(r, [](const EpisodeResult& e) { return e.noticed_reach_ratio(); });
  d["noise_sigma_db"] = column<double>(r, [](const EpisodeResult& e) { return e.noise_sigma_db; });
  d["sweep_noise_sigma_db"] = column<double>(r, [](const EpisodeResult& e) { return e.sweep_noise_sigma_db; });
  d["gain_fallback"] = column<bool>(r, [](const EpisodeResult& e) { return e.gain_fallback; });
  d["geodesic_m"] = column<double>(r, [](const EpisodeResult& e) { return e.geodesic_m; });
  d["contacts"] = column<std::int64_t>(r, [](const EpisodeResult& e) { return e.contacts; });
  d["wall_crossings"] = column<std::int64_t>(r, [](const EpisodeResult& e) { return e.wall_crossings; });
  std::vector<std::string> termination;
  for (const auto& e : r) termination.push_back(e.termination);
  d["termination"] = string_column(termination);
  return d;
}

void check_range(const char* name, std::int64_t v, std::int64_t lo, std::int64_t hi) {
  if (v < lo || v > hi)
    throw py::value_error(std::string(name) + ": must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                          "], got " + std::to_string(v));
}

// x, y[, z] columns of a list of points: prefix_x_m, prefix_y_m[, prefix_z_m].
template <class Items, class F>
void add_xyz(py::dict& d, const std::string& prefix, int dims, const Items& items, F position) {
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < dims; ++a)
    d[py::str(prefix + "_" + axis[a] + "_m")] = column<double>(items, [&](const auto& it) { return position(it)[a]; });
}

py::dict trace_dict(const experiment::Scenario& s, const experiment::Trace& t, const EpisodeResult& r) {
  using experiment::Trace;
  const int dims = s.world.dimensions;
  py::dict moves, iterates, samples, contacts;
  moves["time_s"] = column<double>(t.moves, [](const Trace::Move& m) { return m.time_s; });
  add_xyz(moves, "true", dims, t.moves, [](const Trace::Move& m) { return m.true_position; });
  add_xyz(moves, "odom", dims, t.moves, [](const Trace::Move& m) { return m.odometry; });
  iterates["k"] = column<std::int32_t>(t.iterates, [](const Trace::Iterate& i) { return i.k; });
  add_xyz(iterates, "true", dims, t.iterates, [](const Trace::Iterate& i) { return i.true_position; });
  add_xyz(iterates, "odom", dims, t.iterates, [](const Trace::Iterate& i) { return i.odometry; });
  samples["time_s"] = column<double>(t.samples, [](const Trace::Sample& x) { return x.time_s; });
  std::vector<std::string> nodes;
  for (const auto& x : t.samples) nodes.push_back(s.channel.nodes[x.node].name);
  samples["node"] = string_column(nodes);
  samples["rssi_dbm"] = column<double>(t.samples, [](const Trace::Sample& x) { return x.rssi_dbm; });
  add_xyz(samples, "true", dims, t.samples, [](const Trace::Sample& x) { return x.true_position; });
  add_xyz(samples, "odom", dims, t.samples, [](const Trace::Sample& x) { return x.odometry; });
  add_xyz(contacts, "true", dims, t.contacts, [](const Vec3& p) { return p; });
  auto point = [dims](const Vec3& p) {
    py::array_t<double> a(dims);
    for (int i = 0; i < dims; ++i) a.mutable_data()[i] = p[i];
    return a;
  };
  py::dict result;
  for (const auto& [k, v] : episode_columns({r})) result[k] = v.attr("__getitem__")(0).attr("item")();
  py::dict d;
  d["moves"] = moves;
  d["iterates"] = iterates;
  d["samples"] = samples;
  d["contacts"] = contacts;
  d["optimum"] = point(t.optimum);
  d["estimate"] = point(t.estimate_true);
  d["result"] = result;
  return d;
}

/// Ctrl-C in a notebook or shell stops a long simulate: a few times a second the consumer thread
/// takes the GIL and lets Python run its signal handlers; KeyboardInterrupt then propagates out of
/// run_monte_carlo, which stops its workers (a consumer callback that throws).
class InterruptCheck {
 public:
  void poll() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

void bind_simulate(py::module_& m) {
  m.def(
      "_simulate",
      [](const PyScenario& s, std::int64_t runs, std::optional<std::uint64_t> seed, std::int64_t threads) {
        check_range("runs", runs, 1, 100'000'000);  // the CLI's ranges
        check_range("threads", threads, 1, 256);
        experiment::MonteCarloOptions mc;
        mc.runs = static_cast<std::uint64_t>(runs);
        mc.seed = seed.value_or(s.spec->seed);
        mc.threads = static_cast<int>(threads);
        std::vector<EpisodeResult> results;
        InterruptCheck interrupt;
        mc.on_result = [&](const EpisodeResult& r) {  // on this thread, in index order, without the GIL
          results.push_back(r);
          interrupt.poll();
        };
        experiment::MonteCarloSummary summary;
        {
          py::gil_scoped_release release;
          summary = experiment::run_monte_carlo(*s.spec, mc);
        }
        return py::make_tuple(to_python(experiment::summary_json(*s.spec, mc.seed, summary)), episode_columns(results));
      },
      py::arg("scenario"), py::arg("runs"), py::arg("seed") = py::none(), py::arg("threads") = 1,
      "(summary dict, per-episode column dict); use rftaxis.simulate.");
  m.def(
      "_episode",
      [](const PyScenario& s, std::uint64_t k, std::optional<std::uint64_t> seed) {
        experiment::Trace trace;
        EpisodeResult r;
        {
          py::gil_scoped_release release;
          r = experiment::run_scenario_episode(*s.spec, seed.value_or(s.spec->seed), k, &trace);
        }
        return trace_dict(*s.spec, trace, r);
      },
      py::arg("scenario"), py::arg("k"), py::arg("seed") = py::none(),
      "Trace columns of one episode; use rftaxis.episode.");
}

}  // namespace rftaxis::python
