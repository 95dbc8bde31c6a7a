// rftaxis._rftaxis: the compiled half of the `rftaxis` Python package (python/rftaxis/__init__.py).
#include "bindings.hpp"

PYBIND11_MODULE(_rftaxis, m) {
  m.doc() = "rftaxis: gradient-based RSSI taxis for network robotics (compiled core; import rftaxis).";
  rftaxis::python::bind_errors(m);
  rftaxis::python::bind_scenario(m);
  rftaxis::python::bind_simulate(m);
  rftaxis::python::bind_rssi(m);
  rftaxis::python::bind_calibrate(m);
  rftaxis::python::bind_locate(m);
}
