// rftaxis.Error, rftaxis.ConfigError (file, line, key, reason) and rftaxis.CaptureError
// (byte_offset): the library's error types, with the same text (what()).
#include "bindings.hpp"
#include "rftaxis/core/error.hpp"

namespace rftaxis::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_python(v);
      return d;
    }
    default:
      return py::none();  // binary, discarded: never produced by the library
  }
}

py::array string_column(const std::vector<std::string>& values) {
  py::list l;
  for (const auto& v : values) l.append(py::str(v));
  return py::module_::import("numpy").attr("array")(l, py::arg("dtype") = "U");
}

namespace {
// The Python exception classes, created once when the module is imported (a capture-less
// translator needs them somewhere static; the module is imported once per interpreter).
struct ExceptionTypes {
  py::handle error, config, capture;
};
ExceptionTypes& types() {
  static ExceptionTypes t;
  return t;
}
}  // namespace

void bind_errors(py::module_& m) {
  // Leaked on purpose: the translator may run until the interpreter is finalised.
  auto* error = new py::exception<Error>(m, "Error", PyExc_RuntimeError);
  auto* config = new py::exception<ConfigError>(m, "ConfigError", error->ptr());
  auto* capture = new py::exception<CaptureError>(m, "CaptureError", error->ptr());
  error->doc() = "Base of every error rftaxis raises (rftaxis::Error).";
  config->doc() =
      "A scenario, file or argument that is malformed or impossible. str() reads FILE:LINE: KEY: REASON "
      "(as the CLI prints it); attributes file, line (0: unknown), key, reason.";
  capture->doc() = "A capture file or frame that cannot be read; attribute byte_offset.";
  types() = {error->ptr(), config->ptr(), capture->ptr()};
  py::register_exception_translator([](std::exception_ptr p) {
    const ExceptionTypes& t = types();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      py::object ex = t.config(e.what());
      ex.attr("file") = e.file();
      ex.attr("line") = e.line();
      ex.attr("key") = e.key();
      ex.attr("reason") = e.reason();
      PyErr_SetObject(t.config.ptr(), ex.ptr());
    } catch (const CaptureError& e) {
      py::object ex = t.capture(e.what());
      ex.attr("byte_offset") = e.byte_offset();
      PyErr_SetObject(t.capture.ptr(), ex.ptr());
    } catch (const Error& e) {
      PyErr_SetString(t.error.ptr(), e.what());
    }
  });
}

}  // namespace rftaxis::python
