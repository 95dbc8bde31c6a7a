// rftaxis.Scenario and rftaxis.Field: a scenario read and overridden as the CLI reads it
// (`--scenario FILE --set key=value`), and the radio field of one episode's world, evaluated over
// numpy arrays of points in C++ with the GIL released (the numbers of `rftaxis field --points`).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "rftaxis/core/error.hpp"
#include "rftaxis/experiment/monte_carlo.hpp"
#include "rftaxis/experiment/scenario_yaml.hpp"
#include "rftaxis/experiment/summary_json.hpp"
#include "rftaxis/radio/channel.hpp"

namespace rftaxis::python {

PyScenario PyScenario::parse(std::string yaml, std::string source, std::vector<experiment::Override> overrides) {
  auto spec = std::make_shared<const experiment::Scenario>(experiment::parse_scenario(yaml, source, overrides));
  return PyScenario{std::move(yaml), std::move(source), std::move(overrides), std::move(spec)};
}

namespace {

// A Python value as the YAML text of a --set value: str as written (it is YAML, like --set's),
// bool/int/float/None/sequences/mappings spelt in YAML (floats round-trip: repr).
std::string yaml_value(py::handle v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (v.is_none()) return "null";
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::float_>(v)) {
    const double x = v.cast<double>();
    if (std::isnan(x)) return ".nan";
    if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
    return py::repr(py::float_(x)).cast<std::string>();  // shortest round-trip text
  }
  if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__"))
    return py::str(py::reinterpret_borrow<py::object>(v).attr("__index__")()).cast<std::string>();
  if (py::hasattr(v, "__float__")) return yaml_value(py::reinterpret_borrow<py::object>(v).attr("__float__")());
  if (py::isinstance<py::dict>(v)) {
    std::string out = "{";
    for (const auto& [k, x] : v.cast<py::dict>()) {
      if (out.size() > 1) out += ", ";
      out += py::str(k).cast<std::string>() + ": " + yaml_value(x);
    }
    return out + "}";
  }
  if (py::isinstance<py::sequence>(v) || py::isinstance<py::array>(v)) {
    std::string out = "[";
    for (const auto& x : v) {
      if (out.size() > 1) out += ", ";
      out += yaml_value(x);
    }
    return out + "]";
  }
  throw py::type_error("override value of type " + py::str(v.get_type()).cast<std::string>() +
                       " cannot be written as YAML");
}

// {"taxis.algorithm": "continuous", ...} or ["taxis.algorithm=continuous", ...].
std::vector<experiment::Override> to_overrides(py::handle overrides) {
  std::vector<experiment::Override> out;
  if (py::isinstance<py::dict>(overrides) || py::hasattr(overrides, "items")) {
    for (const auto& item : overrides.attr("items")()) {
      const auto kv = item.cast<py::tuple>();
      if (!py::isinstance<py::str>(kv[0])) throw py::type_error("override keys must be str (key.path)");
      out.push_back({kv[0].cast<std::string>(), yaml_value(kv[1])});
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides))
    throw py::type_error("overrides: expected a mapping {key.path: value} or a list of 'key.path=value'");
  for (const auto& item : overrides) out.push_back(experiment::parse_override(item.cast<std::string>()));
  return out;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "<file>", "cannot open scenario file");  // as load_scenario
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The radio field of one episode's world: experiment::episode_channel(scenario, seed, episode).
struct PyField {
  std::shared_ptr<const radio::Channel> channel;
  int dimensions = 2;
  std::uint64_t seed = 0, episode = 0;
};

std::string shape_text(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
  return shape + (a.ndim() == 1 ? ",)" : ")");
}

/// The points argument as an (N, 2|3) float64 C-contiguous array, or ValueError saying what is
/// wrong. A numpy array is used as it is (never copied behind the caller's back); anything else
/// (a list) is converted.
py::array checked_points(const py::object& points_in, int dimensions) {
  py::array points;
  if (py::isinstance<py::array>(points_in)) {
    points = points_in.cast<py::array>();
    if (!py::isinstance<py::array_t<double>>(points))
      throw py::value_error("points: expected a float64 array, got dtype " +
                            py::str(points.dtype()).cast<std::string>() + " (use points.astype(np.float64))");
  } else {
    points = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points_in);
    if (!points) throw py::value_error("points: expected an (N, 2) or (N, 3) array of float64");
  }
  if (points.ndim() != 2 || (points.shape(1) != 2 && points.shape(1) != 3))
    throw py::value_error("points: expected shape (N, 2) or (N, 3) (x, y[, z] in m), got " + shape_text(points));
  if (dimensions == 3 && points.shape(1) != 3)
    throw py::value_error("points: a 3-D world needs (N, 3) points (x, y, z), got " + shape_text(points));
  if (!(points.flags() & py::array::c_style))
    throw py::value_error(
        "points: array is not C-contiguous (a slice or transpose?); pass np.ascontiguousarray(points)");
  return points;
}

/// points -> (N, nodes) mean or received power [dBm], the loop of experiment::survey (what
/// `field --points` writes); in a 2-D world z is ignored (0), as `field --points` reads x,y[,z].
/// Runs without the GIL; a non-finite row is a ValueError.
py::array_t<double> evaluate(const PyField& f, const py::object& points_in, bool received) {
  const py::array points = checked_points(points_in, f.dimensions);
  const auto n = static_cast<std::size_t>(points.shape(0));
  const auto cols = static_cast<std::size_t>(points.shape(1));
  const std::size_t nodes = f.channel->node_count();
  py::array_t<double> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(nodes)});
  const auto* in = static_cast<const double*>(points.data());
  double* o = out.mutable_data();
  std::size_t bad = n;  // first non-finite row
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n * cols && bad == n; ++i)
      if (!std::isfinite(in[i])) bad = i / cols;
    if (bad == n) {
      const radio::Channel& ch = *f.channel;
      for (std::size_t i = 0; i < n; ++i) {
        const double* p = in + i * cols;
        const Vec3 x(p[0], p[1], f.dimensions == 3 ? p[2] : 0.0);
        for (std::size_t k = 0; k < nodes; ++k) o[i * nodes + k] = received ? ch.received_dbm(k, x) : ch.mean_dbm(k, x);
      }
    }
  }
  if (bad != n) throw py::value_error("points: row " + std::to_string(bad) + " is not finite");
  return out;
}

std::vector<std::string> node_names(const radio::Channel& c) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < c.node_count(); ++i) names.push_back(c.node(i).name);
  return names;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"doc(
A scenario (docs/scenario-format.md), read and validated exactly as the CLI reads
``--scenario FILE --set key.path=value``. Immutable: with_overrides() returns a new one.
Errors raise rftaxis.ConfigError with the CLI's ``FILE:LINE: KEY: REASON`` text.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path) { return PyScenario::parse(read_text(path), path.string(), {}); },
          py::arg("path"), "Reads a scenario YAML file (relative file names in it are relative to its folder).")
      .def_static(
          "from_yaml",
          [](std::string text, std::string source) {
            return PyScenario::parse(std::move(text), std::move(source), {});
          },
          py::arg("text"), py::arg("source") = "<python>",
          "Parses scenario YAML text; `source` names it in errors (and, if it is a path, is the folder "
          "relative file names are read from).")
      .def_static(
          "default", [] { return PyScenario::parse(experiment::default_scenario_yaml(), "<built-in default>", {}); },
          "The built-in default scenario (the CLI's without --scenario).")
      .def(
          "with_overrides",
          [](const PyScenario& s, const py::object& overrides) {
            auto all = s.overrides;
            for (auto& o : to_overrides(overrides)) all.push_back(std::move(o));
            return PyScenario::parse(s.yaml, s.source, std::move(all));
          },
          py::arg("overrides"), R"doc(
A new scenario with overrides applied after this one's, as ``--set`` does: a mapping
``{"taxis.algorithm": "continuous", "taxis.continuous.window_m": 2.5}`` or a list of
``"key.path=value"`` strings. A str value is YAML text (like --set's); numbers, bools, None,
lists and dicts are written as YAML.
)doc")
      .def(
          "to_yaml",
          [](const PyScenario& s) { return experiment::effective_scenario_yaml(s.yaml, s.source, s.overrides); },
          "The effective scenario document (overrides applied); Scenario.from_yaml() reads it back to the same "
          "scenario (relative file names stay relative to the original file's folder: pass source=).")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.source; }, "The file (or name) it came from.")
      .def_property_readonly(
          "overrides",
          [](const PyScenario& s) {
            std::vector<std::string> out;
            for (const auto& o : s.overrides) out.push_back(o.path + "=" + o.value);
            return out;
          },
          "The overrides applied, as 'key.path=value'.")
      .def_property_readonly(
          "seed", [](const PyScenario& s) { return s.spec->seed; }, "The scenario's master seed.")
      .def_property_readonly(
          "dimensions", [](const PyScenario& s) { return s.spec->world.dimensions; }, "2 or 3.")
      .def_property_readonly(
          "algorithm", [](const PyScenario& s) { return experiment::algorithm_label(*s.spec); },
          "taxis.algorithm (with the estimator for fdsa), as simulate's summary names it.")
      .def_property_readonly(
          "node_names",
          [](const PyScenario& s) {
            std::vector<std::string> names;
            for (const auto& n : s.spec->channel.nodes) names.push_back(n.name);
            return names;
          },
          "The nodes, in the order of the field's columns.")
      .def_property_readonly("success_radius_m", [](const PyScenario& s) { return s.spec->success_radius_m; })
      .def_property_readonly(
          "bounds",
          [](const PyScenario& s) {
            const auto& w = s.spec->world;
            return py::make_tuple(py::make_tuple(w.bounds_min.x(), w.bounds_min.y(), w.bounds_min.z()),
                                  py::make_tuple(w.bounds_max.x(), w.bounds_max.y(), w.bounds_max.z()));
          },
          "((x_min, y_min, z_min), (x_max, y_max, z_max)) of world.bounds [m].")
      .def(
          "field",
          [](const PyScenario& s, std::uint64_t episode, std::optional<std::uint64_t> seed) {
            const std::uint64_t master = seed.value_or(s.spec->seed);
            PyField f;
            {
              py::gil_scoped_release release;
              f.channel = std::make_shared<const radio::Channel>(experiment::episode_channel(*s.spec, master, episode));
            }
            f.dimensions = s.spec->world.dimensions;
            f.seed = master;
            f.episode = episode;
            return f;
          },
          py::arg("episode") = 0, py::arg("seed") = py::none(),
          "The radio field of episode `episode`'s world under master seed `seed` (default: the scenario's): "
          "the world simulate's episode k drives in, and what `rftaxis field --episode K` samples.")
      .def("__repr__", [](const PyScenario& s) {
        std::string r = "<rftaxis.Scenario " + s.source + ", " + experiment::algorithm_label(*s.spec);
        for (const auto& o : s.overrides) r += ", " + o.path + "=" + o.value;
        return r + ">";
      });

  py::class_<PyField>(m, "Field", R"doc(
The radio field of one episode's world (Scenario.field()). mean_dbm and received_dbm take an
(N, 2) or (N, 3) float64, C-contiguous array of points [m] and return an (N, nodes) float64
array [dBm], computed in C++ with the GIL released; the same numbers as
``rftaxis field --points`` (in a 2-D world z is ignored).
)doc")
      .def(
          "mean_dbm", [](const PyField& f, const py::object& points) { return evaluate(f, points, false); },
          py::arg("points"), "Large-scale received power [dBm]: path loss, walls, shadowing (no fading). (N, nodes).")
      .def(
          "received_dbm", [](const PyField& f, const py::object& points) { return evaluate(f, points, true); },
          py::arg("points"), "What the antenna sees [dBm]: mean_dbm + small-scale fading. (N, nodes).")
      .def_property_readonly("node_names", [](const PyField& f) { return node_names(*f.channel); })
      .def_property_readonly("dimensions", [](const PyField& f) { return f.dimensions; })
      .def_property_readonly("wavelength_m", [](const PyField& f) { return f.channel->wavelength_m(); })
      .def_property_readonly(
          "seed", [](const PyField& f) { return f.seed; }, "The master seed of this world.")
      .def_property_readonly("episode", [](const PyField& f) { return f.episode; })
      .def("__repr__", [](const PyField& f) {
        return "<rftaxis.Field episode " + std::to_string(f.episode) + ", seed " + std::to_string(f.seed) + ", " +
               std::to_string(f.channel->node_count()) + " nodes>";
      });
}

}  // namespace rftaxis::python
