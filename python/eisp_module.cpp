// The Python module eisp._eisp (SPEC §8), re-exported by the package eisp (python/eisp/__init__.py).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "convert.h"

PYBIND11_MODULE(_eisp, m) {
  m.doc() =
      "eisp: energy-constrained active exploration under incremental-resolution symbolic perception (the EISP "
      "planner of Kamale, Haesaert, Vasile, CDC 2023). See docs/python.md.";
  m.attr("__version__") = EISP_VERSION;
  eisp::python::register_exceptions(m);
  eisp::python::bind_scenario(m);
  eisp::python::bind_mission(m);
  eisp::python::bind_runs(m);
}
