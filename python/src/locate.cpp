// rftaxis.locate: `rftaxis locate SURVEY` as a call (experiment::run_locate): the report the CLI's
// --json prints, and per node the posterior as numpy arrays, with the GIL released while it runs.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <filesystem>
#include <optional>

#include "bindings.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/locate_run.hpp"

namespace rftaxis::python {
namespace {

// One node's posterior: p(cell) as a (height, width) array (row 0 the bottom row, y up), p(cell, h) as
// (heights, height, width), the cell centres' axes, and the height hypotheses with their posterior.
py::dict posterior_arrays(const locate::Posterior& p) {
  const auto& g = p.grid;
  const auto ny = static_cast<py::ssize_t>(g.height), nx = static_cast<py::ssize_t>(g.width);
  const auto nh = static_cast<py::ssize_t>(p.heights_m.size());
  py::array_t<double> cell({ny, nx}), full({nh, ny, nx}), xs(nx), ys(ny), hs(nh), ph(nh);
  std::copy(p.cell_probability.begin(), p.cell_probability.end(), cell.mutable_data());
  std::copy(p.probability.begin(), p.probability.end(), full.mutable_data());
  for (py::ssize_t i = 0; i < nx; ++i) xs.mutable_data()[i] = g.centre_of({static_cast<int>(i), 0}).x();
  for (py::ssize_t j = 0; j < ny; ++j) ys.mutable_data()[j] = g.centre_of({0, static_cast<int>(j)}).y();
  std::copy(p.heights_m.begin(), p.heights_m.end(), hs.mutable_data());
  std::copy(p.height_probability.begin(), p.height_probability.end(), ph.mutable_data());
  py::dict d;
  d["probability"] = cell;
  d["probability_by_height"] = full;
  d["x_m"] = xs;
  d["y_m"] = ys;
  d["heights_m"] = hs;
  d["height_probability"] = ph;
  d["reference_z_m"] = p.reference_z_m;
  return d;
}

}  // namespace

void bind_locate(py::module_& m) {
  const locate::LocateOptions d;  // the library's defaults are the Python defaults
  const experiment::LocateRequest dr;
  m.def(
      "_locate",
      [](const std::filesystem::path& survey, const PyScenario* scenario, std::optional<std::array<double, 4>> bounds,
         double margin_m, std::vector<std::string> nodes, std::optional<std::filesystem::path> truth, double grid_m,
         std::vector<double> heights_m, double bin_m, double correlation_m, double weight, double radius_m,
         double curve_step_m) {
        experiment::LocateRequest q;
        q.survey = survey;
        if (scenario) q.scenario = *scenario->spec;
        q.bounds = bounds;
        q.margin_m = margin_m;
        q.nodes = std::move(nodes);
        q.truth = std::move(truth);
        q.options.grid_m = grid_m;
        q.options.heights_m = std::move(heights_m);
        q.options.bin_m = bin_m;
        q.options.correlation_m = correlation_m;
        q.options.weight = weight;
        q.options.radius_m = radius_m;
        q.curve_step_m = curve_step_m;
        experiment::LocateReport report;
        {
          py::gil_scoped_release release;
          report = experiment::run_locate(q);
        }
        py::dict posteriors;
        for (const auto& n : report.nodes) posteriors[py::str(n.name)] = posterior_arrays(n.posterior);
        return py::make_tuple(to_python(report.json), posteriors);
      },
      py::arg("survey"), py::arg("scenario") = py::none(), py::arg("bounds") = py::none(),
      py::arg("margin_m") = dr.margin_m, py::arg("nodes") = std::vector<std::string>{}, py::arg("truth") = py::none(),
      py::arg("grid_m") = d.grid_m, py::arg("heights_m") = d.heights_m, py::arg("bin_m") = d.bin_m,
      py::arg("correlation_m") = d.correlation_m, py::arg("weight") = d.weight, py::arg("radius_m") = d.radius_m,
      py::arg("curve_step_m") = dr.curve_step_m, "(report dict, {node: posterior arrays}); use rftaxis.locate.");
}

}  // namespace rftaxis::python
