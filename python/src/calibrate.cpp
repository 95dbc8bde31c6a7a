// rftaxis.calibrate: `rftaxis calibrate` as a call (experiment::run_calibration): the report
// `calibrate --json` prints and the radio block (radio.yaml), with the GIL released while it fits.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <map>
#include <optional>

#include "bindings.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/calibration_run.hpp"

namespace rftaxis::python {
namespace {

struct CalibrateArgs {
  std::filesystem::path survey;
  std::optional<std::map<std::string, std::vector<double>>> nodes;
  std::optional<std::filesystem::path> nodes_file, test;
  const PyScenario* scenario = nullptr;
};

experiment::CalibrationRequest make_request(const CalibrateArgs& a) {
  experiment::CalibrationRequest r;
  r.survey = a.survey;
  r.nodes_source = "nodes";
  if (a.nodes)
    for (const auto& [name, xyz] : *a.nodes) {
      if (!io::valid_node_name(name)) throw ConfigError("nodes", 0, "nodes", "bad node name '" + name + "'");
      if (xyz.size() != 2 && xyz.size() != 3)
        throw ConfigError("nodes", 0, "nodes", "expected 2 or 3 coordinates for node '" + name + "'");
      r.nodes.push_back({name, Vec3(xyz[0], xyz[1], xyz.size() == 3 ? xyz[2] : 0.0), 0});
    }
  if (a.nodes_file) r.nodes_file = *a.nodes_file;
  if (a.test) r.test = *a.test;
  if (a.scenario) r.scenario = *a.scenario->spec;
  return r;
}

}  // namespace

void bind_calibrate(py::module_& m) {
  const calibrate::CalibrationOptions d;  // the library's defaults are the Python defaults
  const experiment::CalibrationRequest dr;
  m.def(
      "_calibrate",
      [](const std::filesystem::path& survey, std::optional<std::map<std::string, std::vector<double>>> nodes,
         std::optional<std::filesystem::path> nodes_file, const PyScenario* scenario,
         std::optional<std::filesystem::path> test, double reference_distance_m, double min_distance_m,
         double bin_width_m, double max_lag_m, double confidence, int bootstrap, double block_m,
         std::size_t min_readings, int neighbours, bool global_kriging, bool maximum, std::uint64_t seed, int threads) {
        experiment::CalibrationRequest r =
            make_request({survey, std::move(nodes), std::move(nodes_file), std::move(test), scenario});
        r.fit.law.reference_distance_m = reference_distance_m;
        r.fit.law.min_distance_m = min_distance_m;
        r.fit.semivariogram.bin_width_m = bin_width_m;
        r.fit.semivariogram.max_lag_m = max_lag_m;
        r.fit.confidence = confidence;
        r.fit.bootstrap_resamples = bootstrap;
        r.fit.block_m = block_m;
        r.fit.seed = seed;
        r.fit.threads = threads;
        r.min_readings = min_readings;
        r.neighbours = neighbours;
        r.global_kriging = global_kriging;
        r.maximum = maximum;
        experiment::CalibrationRun run;
        {
          py::gil_scoped_release release;
          run = experiment::run_calibration(r);
        }
        return py::make_tuple(to_python(run.report), run.radio_yaml);
      },
      py::arg("survey"), py::arg("nodes") = py::none(), py::arg("nodes_file") = py::none(),
      py::arg("scenario") = py::none(), py::arg("test") = py::none(),
      py::arg("reference_distance_m") = d.law.reference_distance_m, py::arg("min_distance_m") = d.law.min_distance_m,
      py::arg("bin_width_m") = d.semivariogram.bin_width_m, py::arg("max_lag_m") = d.semivariogram.max_lag_m,
      py::arg("confidence") = d.confidence, py::arg("bootstrap") = d.bootstrap_resamples,
      py::arg("block_m") = d.block_m, py::arg("min_readings") = dr.min_readings, py::arg("neighbours") = dr.neighbours,
      py::arg("global_kriging") = dr.global_kriging, py::arg("maximum") = dr.maximum, py::arg("seed") = d.seed,
      py::arg("threads") = d.threads, "(report dict, radio block YAML); use rftaxis.calibrate.");
}

}  // namespace rftaxis::python
