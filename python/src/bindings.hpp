#pragma once
// The Python extension module rftaxis._rftaxis (docs/python.md): a thin adapter over the library.
// Each bind_* adds one part of the API; the Python package (python/rftaxis/__init__.py) wraps the
// column dictionaries it returns into structured arrays and DataFrames.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rftaxis/experiment/scenario.hpp"

namespace rftaxis::python {

namespace py = pybind11;

/// A scenario as Python sees it: the YAML it came from, its source name and the overrides applied,
/// with the parsed, validated scenario. Immutable: with_overrides() returns a new one.
struct PyScenario {
  std::string yaml, source;
  std::vector<experiment::Override> overrides;
  std::shared_ptr<const experiment::Scenario> spec;

  /// Parses exactly as the CLI does (`--scenario FILE --set ...`). Throws ConfigError.
  static PyScenario parse(std::string yaml, std::string source, std::vector<experiment::Override> overrides);
};

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);   // Scenario, Field
void bind_simulate(py::module_& m);   // simulate, episode
void bind_rssi(py::module_& m);       // read_rssi
void bind_calibrate(py::module_& m);  // calibrate
void bind_locate(py::module_& m);     // locate

/// nlohmann::json -> dict / list / float / int / str / bool / None.
py::object to_python(const nlohmann::json& j);

/// A 1-D numpy array of the values f(item) for each item.
template <class T, class Items, class F>
py::array_t<T> column(const Items& items, F f) {
  py::array_t<T> a(static_cast<py::ssize_t>(items.size()));
  T* out = a.mutable_data();
  std::size_t i = 0;
  for (const auto& item : items) out[i++] = static_cast<T>(f(item));
  return a;
}

/// A numpy array of Python str (dtype '<U...') from a vector of names.
py::array string_column(const std::vector<std::string>& values);

}  // namespace rftaxis::python
